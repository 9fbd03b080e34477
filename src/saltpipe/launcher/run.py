"""`saltpipe run [SNAKEMAKE ARGUMENTS ...]`, what `make reproduce` calls: the config those
arguments name (launcher.arguments: --configfile, else config/config.yaml, the workflow
profile's; --config over it) read and validated as `saltpipe check` does, and only when it
is good, `snakemake` with the same arguments (the same interpreter's; its exit status).
A bad config stops here with saltpipe's message, before Snakemake starts.

A run killed by SIGKILL or a power loss leaves Snakemake's locks (.snakemake/locks), and
Snakemake refuses the next run that writes the same files ("Directory cannot be locked").
Snakemake decides that; when this directory holds locks, the run is watched and, if it
fails with the locks still there, this says what happened and how to clear them.
"""
from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
from pathlib import Path

UNLOCK_HINT = (
    "saltpipe: Snakemake found the locks of an earlier run in {locks} and refused to start "
    "(above). A run stopped by SIGKILL or a power loss leaves them. If no other Snakemake "
    "runs in this directory, remove them with\n"
    "    make reproduce ARGS=--unlock      (or: snakemake --unlock)\n"
    "then run again, with ARGS=--rerun-incomplete if Snakemake names the incomplete files "
    "of the killed jobs (docs/users-guide.md, \"Resume an interrupted run\").")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Every argument is snakemake's: the parser only documents them, for --help."""
    parser.add_argument("snakemake_args", nargs="*", metavar="ARGS",
                        help="snakemake's arguments, e.g. --cores 2 --configfile config/ci.yaml "
                             "(`snakemake --help` lists them)")


def parse_arguments(parser: argparse.ArgumentParser, argv) -> argparse.Namespace:
    """The command line, every argument snakemake's (argparse would take `-n` or `--cores`
    for options of its own, even after a REMAINDER); the parser answers --help, given
    alone (saltpipe.cli calls this in place of parser.parse_args)."""
    argv = list(argv)
    if argv in (["-h"], ["--help"]):
        return parser.parse_args(argv)
    return argparse.Namespace(snakemake_args=argv)


def snakemake_command(argv) -> list[str]:
    """snakemake with argv, on this interpreter (the environment saltpipe runs in)."""
    return [sys.executable, "-m", "snakemake", *argv]


def lock_files(directory) -> list[Path]:
    """Snakemake's lock files in a working directory (its file persistence: .snakemake/locks)."""
    locks = Path(directory or ".") / ".snakemake" / "locks"
    return sorted(locks.glob("*.lock")) if locks.is_dir() else []


def config_problem(sources) -> str | None:
    """saltpipe's message for the config a command line names (its ConfigSources), or None
    when it is good."""
    from ..config import ConfigError
    from ..config.sources import config_values
    from .arguments import checked_config, default_configfile

    files = list(sources.configfiles)
    try:
        if not files and (sources.no_workflow_profile or sources.profile_given):
            # the file comes from a profile (or there is none): the Snakefile validates it
            config_values(sources.config)
        else:
            checked_config(files or [default_configfile()], sources.config)
    except ConfigError as err:
        return str(err)
    return None


def _watched(command, locks_dir) -> int:
    """Run command as a child (Ctrl-C reaches it, not this process) and, if it fails with
    the locks still there, say how to clear them."""
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        status = subprocess.call(command)
    finally:
        signal.signal(signal.SIGINT, previous)
    if status != 0 and lock_files(locks_dir):
        print(UNLOCK_HINT.format(locks=Path(locks_dir or ".") / ".snakemake" / "locks"),
              file=sys.stderr)
    return status


def run(args) -> int:
    argv = list(args.snakemake_args)
    if argv[:1] == ["--"]:
        argv = argv[1:]
    from .arguments import config_sources

    sources = config_sources(argv)
    problem = config_problem(sources)
    if problem is not None:
        print(f"saltpipe: {problem}\nsaltpipe: nothing was run (`saltpipe check FILE` "
              "checks a config alone)", file=sys.stderr)
        return 1
    command = snakemake_command(argv)
    sys.stdout.flush()
    sys.stderr.flush()
    if lock_files(sources.directory) and not {"--unlock", "--nolock"} & set(argv):
        return _watched(command, sources.directory)
    os.execv(command[0], command)    # (this process becomes snakemake: its exit status)
    return 0
