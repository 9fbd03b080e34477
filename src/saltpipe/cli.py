"""The `saltpipe` command (a [project.scripts] entry point): saltpipe's own tools beside the
workflow, which Snakemake runs (`make reproduce`, `snakemake --cores 2`).

    saltpipe --version
    saltpipe <command> --help

Each command lives in a module of its own and is registered in COMMANDS as (module, its
one-line help); the module has `add_arguments(parser)` and `run(args) -> int` (the exit
status), and may have `parse_arguments(parser, argv)` in place of parser.parse_args. A module is imported only when its command runs, so that `saltpipe --help` stays
quick and a command pulls in only what it uses.
"""
from __future__ import annotations

import argparse
import importlib
import sys

#: command -> (the module that implements it, its one-line help)
COMMANDS: dict[str, tuple[str, str]] = {
    "plan": (".plan.command", "estimate a run's jobs, job time and wall time before running it"),
    "check": (".launcher.check", "read and validate a config as a run would, running nothing"),
    "run": (".launcher.run", "check the config, then run snakemake with the same arguments"),
}


def parser() -> argparse.ArgumentParser:
    """The command line of `saltpipe` with every command of COMMANDS (modules not imported)."""
    from . import __version__

    top = argparse.ArgumentParser(
        prog="saltpipe",
        description="saltpipe's tools beside the workflow (which `make reproduce` or "
                    "`snakemake --cores 2` runs).")
    top.add_argument("--version", action="version", version=f"saltpipe {__version__}")
    commands = top.add_subparsers(dest="command", metavar="COMMAND")
    for name, (_, help_text) in COMMANDS.items():
        # add_help=False: the command's --help is its module's parser's
        commands.add_parser(name, help=help_text, add_help=False)
    return top


def main(argv=None) -> int:
    """Run `saltpipe COMMAND ...`; returns the exit status (2 for a bad command line)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    top = parser()
    # the command's own arguments are parsed by its module's parser, built only now
    args, rest = top.parse_known_args(argv)
    if args.command is None:
        top.print_help()
        return 2
    module = importlib.import_module(COMMANDS[args.command][0], __package__)
    sub = argparse.ArgumentParser(prog=f"saltpipe {args.command}",
                                  description=COMMANDS[args.command][1])
    module.add_arguments(sub)
    # (a module that passes its arguments on unparsed, as `saltpipe run` does, parses them)
    parse = getattr(module, "parse_arguments", None)
    args = parse(sub, rest) if parse is not None else sub.parse_args(rest)
    return int(module.run(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
