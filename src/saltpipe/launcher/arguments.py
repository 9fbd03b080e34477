"""The config a Snakemake command line names, and its check (saltpipe check, saltpipe run).

Snakemake's own argparse takes `--configfile`/`--configfiles` with nargs="+" (every argument
after it up to the next option, targets included) and `--config`/`-C` with nargs="*"; a
second `--configfile` replaces the first. The parser here has those options alone (and
--workflow-profile, --profile, --directory/-d), so it finds them where Snakemake does; the
rest of the command line is left to Snakemake. Abbreviated spellings (`--configf`) are
not recognised here: spell the options out.
"""
from __future__ import annotations

import argparse
import os
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class ConfigSources:
    """What a Snakemake command line says about its config."""
    configfiles: tuple[str, ...]      # as given (empty: none on the command line)
    config: tuple[str, ...]           # the --config KEY=VALUE entries
    profile_given: bool               # --profile, $SNAKEMAKE_PROFILE or a --workflow-profile
    no_workflow_profile: bool         # --workflow-profile none
    directory: str | None             # --directory


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="snakemake", add_help=False, allow_abbrev=False)
    parser.add_argument("--configfile", "--configfiles", nargs="+", default=None)
    parser.add_argument("--config", "-C", nargs="*", default=None)
    parser.add_argument("--workflow-profile")
    parser.add_argument("--profile")
    parser.add_argument("--directory", "-d")
    return parser


def config_sources(argv) -> ConfigSources:
    """The config arguments of a snakemake command line (SystemExit 2, argparse's, for one
    Snakemake would refuse as well: --configfile with no file)."""
    args, _ = _parser().parse_known_args(list(argv))
    return ConfigSources(
        configfiles=tuple(args.configfile or ()), config=tuple(args.config or ()),
        profile_given=bool(args.profile and args.profile != "none"
                           or os.environ.get("SNAKEMAKE_PROFILE")
                           or args.workflow_profile not in (None, "none")),
        no_workflow_profile=args.workflow_profile == "none", directory=args.directory)


def checked_config(files, entries=()) -> dict:
    """The files and --config entries merged as Snakemake merges them and validated as the
    Snakefile validates them (the analytical threshold resolving a sweep's
    Sh_over_critical); ConfigError otherwise."""
    from .. import analytic_critical_shields
    from ..config import validate
    from ..config.sources import merged_config

    return validate(merged_config(files, entries), critical_shields=analytic_critical_shields)


def default_configfile() -> Path:
    """The config a run of this workflow uses when it names none (the workflow profile's)."""
    from ..workflow import DEFAULT_CONFIGFILE

    return DEFAULT_CONFIGFILE
