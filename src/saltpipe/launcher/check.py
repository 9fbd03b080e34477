"""`saltpipe check [CONFIG ...] [--configfile CONFIG ...] [--config KEY=VALUE ...]`: read a
config as Snakemake would (its files in order, then the --config values: config.sources),
validate it as the Snakefile does, and say "ok" with its cases, or every problem, each
naming the file and line or the key. Runs nothing and imports no Snakemake.

With no file: config/config.yaml, the workflow's default (its profile's configfile).
Exit status 0 for a good config, 1 for a bad one, 2 for a bad command line.
"""
from __future__ import annotations

import argparse
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="*", metavar="CONFIG",
                        help="config files, merged in order (default: config/config.yaml)")
    parser.add_argument("--configfile", "--configfiles", nargs="+", action="extend",
                        default=[], metavar="CONFIG", help="more config files, as snakemake's")
    parser.add_argument("--config", "-C", nargs="*", action="extend", default=[],
                        metavar="KEY=VALUE", help="values merged over the files, as snakemake's")


def summary(config: dict) -> str:
    """One line for a good config: its cases, its sweep and the figures' main case."""
    from ..config import case_name

    names = [case_name(c["St"], c["Sh"]) for c in config["cases"]]
    shown = ", ".join(names[:6]) + (f", ... ({len(names) - 6} more)" if len(names) > 6 else "")
    swept = sum("sweep_point" in c for c in config["cases"])
    sweep = f", {swept} from the sweep" if swept else ""
    main = case_name(config["figures"]["main_case"]["St"], config["figures"]["main_case"]["Sh"])
    return f"{len(names)} cases{sweep} ({shown}); main case {main}"


def run(args) -> int:
    from ..config import ConfigError
    from .arguments import checked_config, default_configfile

    files = [*args.files, *args.configfile] or [default_configfile()]
    try:
        config = checked_config(files, args.config)
    except ConfigError as err:
        print(f"saltpipe: {err}", file=sys.stderr)
        return 1
    given = " ".join(str(f) for f in files) + "".join(f" --config {e}" for e in args.config)
    print(f"ok: {given}: {summary(config)}")
    return 0
