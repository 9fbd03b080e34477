"""The Snakemake workflow seen from Python: the `snakemake` object of one job, for running a
workflow script by hand, and the jobs a target schedules.

Snakemake gives each script of workflow/scripts a `snakemake` object (input, output, params,
log, wildcards, config of its job). Run by hand, a script builds the same object with
mock_snakemake, from the Snakefile and a config, as Snakemake would for that job:

    python workflow/scripts/pt_analytic.py case=St100_Sh0.05
    python workflow/scripts/critical_shields.py --configfile config/ci.yaml

Paths are relative to the current directory, as in a `snakemake` run from it; the inputs
must exist (a script run by hand builds its own output, nothing before it). In the package,
this module alone knows about Snakemake (besides it, only workflow/ does), through its public
API; the few internals it needs are read in saltpipe.snakemake_internals alone.

Every script starts with snakemake_object(rule, globals()): Snakemake's object when Snakemake
runs it, mock_snakemake's from its command line when run by hand, its log configured either
way; a figure script ends with save_figures, each figure to its files among the outputs.
"""
from __future__ import annotations

import argparse
import json
import sys
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

#: the workflow of the repository this package is installed from (pip install -e)
SNAKEFILE = Path(__file__).resolve().parents[2] / "Snakefile"


#: the config a run uses when it names none: the workflow profile's (profiles/default)
DEFAULT_CONFIGFILE = SNAKEFILE.parent / "config" / "config.yaml"


def workflow_config(config) -> dict:
    """The validated config of a run: the `config` of the Snakefile, which Snakemake filled
    from the --configfile files (config/config.yaml when none is named: the workflow
    profile's `configfile`) and the --config values merged over them.

    Raises saltpipe.config.ConfigError for an invalid config, and for none at all (a run with
    --workflow-profile none, or saltpipe used as a module with no `config:`).
    """
    from . import analytic_critical_shields
    from .config import ConfigError, validate

    if not config:
        raise ConfigError(
            "no config given: a run of this workflow reads config/config.yaml through its "
            "workflow profile (profiles/default, configfile:); with --workflow-profile none "
            "give --configfile FILE, and as a module give its config: (docs/users-guide.md, "
            "\"Which config a run uses\")")
    return validate(dict(config), critical_shields=analytic_critical_shields)


class CommandLineJSON(dict):
    """A rule's params value that its shell command reads as JSON ({params.x:q} formats it
    with str). Snakemake's params trigger records its repr, which stays the dict's: giving a
    rule's value this type re-runs none of its jobs."""

    def __str__(self) -> str:
        return json.dumps(self)


@dataclass(frozen=True)
class ScheduledJob:
    """One job of a DAG: its rule, its wildcards, its benchmark file (None without) and the
    jobs it needs (their indices in scheduled_jobs' list)."""
    rule: str
    wildcards: dict
    benchmark: str | None
    needs: tuple[int, ...] = ()


@contextmanager
def _workflow(configfile=None):
    """The loaded workflow, in the current directory, with config/config.yaml or configfile
    (as `snakemake` with its workflow profile, or with --configfile, would read it)."""
    from snakemake.api import SnakemakeApi
    from snakemake.settings.enums import Quietness
    from snakemake.settings.types import ConfigSettings, OutputSettings, ResourceSettings

    if not SNAKEFILE.exists():
        raise FileNotFoundError(f"{SNAKEFILE} not found: saltpipe.workflow needs the repository "
                                "(pip install -e .)")
    configfiles = [Path(configfile if configfile is not None else DEFAULT_CONFIGFILE).resolve()]
    with SnakemakeApi(OutputSettings(quiet={Quietness.ALL})) as api:
        yield api.workflow(ResourceSettings(cores=1), ConfigSettings(configfiles=configfiles),
                           snakefile=SNAKEFILE)


def _jobs(workflow_api, targets=()):
    """The jobs of the forced DAG of targets (default: the Snakefile's default target), as
    `snakemake -n --forceall` would plan them."""
    from snakemake.settings.types import DAGSettings

    from .snakemake_internals import dag_jobs

    # the public API runs or prints a DAG but does not hand it out (snakemake_internals)
    return dag_jobs(workflow_api.dag(DAGSettings(targets=frozenset(targets), forceall=True)))


def scheduled_jobs(targets=(), configfile=None) -> list[ScheduledJob]:
    """Every job that targets (default: rule all) need, with config/config.yaml or
    configfile, whether or not its output exists."""
    from .snakemake_internals import dependencies

    with _workflow(configfile) as workflow_api:
        jobs = _jobs(workflow_api, targets)
        return [ScheduledJob(job.rule.name, dict(job.wildcards),
                             None if job.benchmark is None else str(job.benchmark), needs)
                for job, needs in zip(jobs, dependencies(workflow_api, jobs))]


def mock_snakemake(rule: str, configfile=None, **wildcards):
    """The `snakemake` object Snakemake would give the script of one job of `rule`, with
    config/config.yaml (the Snakefile's default) or `configfile`, and the parent folders of its
    output and log files made.

    wildcards: the job's wildcards as strings (case="St100_Sh0.05"); those left out are
    chosen from the jobs of the default target, which must leave exactly one job.
    """
    from snakemake.io import apply_wildcards
    from snakemake.iocontainers import Snakemake

    from .snakemake_internals import loaded_workflow

    with _workflow(configfile) as workflow_api:
        workflow = loaded_workflow(workflow_api)      # the Snakefile read, the config validated
        if not workflow.is_rule(rule):
            raise ValueError(f"no rule {rule!r} in {SNAKEFILE} (rules: "
                             f"{', '.join(sorted(r.name for r in workflow.rules))})")
        names = set(workflow.get_rule(rule).wildcard_names)
        if set(wildcards) - names:
            raise ValueError(f"rule {rule} has no wildcard "
                             f"{', '.join(sorted(set(wildcards) - names))} "
                             f"(its wildcards: {', '.join(sorted(names)) or 'none'})")
        if not names:
            targets = [rule]
        elif set(wildcards) == names:
            targets = [apply_wildcards(str(workflow.get_rule(rule).output[0]), wildcards)]
        else:
            targets = []     # choose among the default target's jobs of the rule
        found = [job for job in _jobs(workflow_api, targets) if job.rule.name == rule
                 and all(job.wildcards.get(k) == str(v) for k, v in wildcards.items())]
        given = " ".join(f"{k}={v}" for k, v in wildcards.items())
        if not found:
            raise ValueError(f"rule {rule}: no job with {given} in this config's workflow")
        if len(found) > 1:
            choices = "; ".join(" ".join(f"{k}={v}" for k, v in job.wildcards.items())
                                for job in found)
            raise ValueError(f"rule {rule}: {len(found)} jobs in this config's workflow"
                             + (f" with {given}" if given else "") + f" ({choices}): name one "
                             f"with its wildcards ({', '.join(sorted(names))})")
        job = found[0]
        for path in [*job.output, *job.log]:
            Path(path).parent.mkdir(parents=True, exist_ok=True)
        return Snakemake(job.input, job.output, job.params, job.wildcards, job.threads,
                         job.resources, job.log, workflow.config, job.rule.name, None,
                         str(SNAKEFILE.parent / "workflow" / "scripts"))


def command_line(argv=None) -> dict:
    """mock_snakemake's keywords from a script's command line:
    [--configfile FILE] [WILDCARD=VALUE ...]."""
    parser = argparse.ArgumentParser(
        description="Run one job of the workflow's rule by hand, with config/config.yaml "
                    "or --configfile (saltpipe.workflow.mock_snakemake).")
    parser.add_argument("--configfile", help="the config to use instead of config/config.yaml")
    parser.add_argument("wildcards", nargs="*", metavar="WILDCARD=VALUE",
                        help="the job's wildcards, e.g. case=St100_Sh0.05")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    wildcards = {}
    for item in args.wildcards:
        name, sep, value = item.partition("=")
        if not sep or not name:
            parser.error(f"{item!r}: give a wildcard as NAME=VALUE")
        wildcards[name] = value
    return {"configfile": args.configfile, **wildcards}


def snakemake_object(rule: str, namespace: dict, argv=None):
    """The `snakemake` object of a workflow script's job, with saltpipe's log going to the
    job's log file (stages.configure_logging): the one Snakemake put in the script's
    `namespace` (its globals()), or, run by hand, mock_snakemake's for `rule` from the
    command line (argv, default sys.argv[1:]: [--configfile FILE] [WILDCARD=VALUE ...])."""
    job = namespace.get("snakemake")
    if job is None:     # run by hand, not by Snakemake
        job = mock_snakemake(rule, **command_line(argv))
    from .stages import configure_logging

    configure_logging(job.log[0])
    return job


def figure_outputs(outputs) -> dict[str, list[str]]:
    """{figure: its files} of a figure rule's outputs, figure after figure in their order
    (results/figures/<name>.pdf, <name>.png: saltpipe.targets.figure_paths)."""
    files: dict[str, list[str]] = {}
    for path in outputs:
        files.setdefault(Path(path).stem, []).append(str(path))
    return files


def save_figures(figures, outputs, dpi: int) -> None:
    """Save a figure rule's figures to its outputs (plotting.save: every format, atomically):
    `figures`, one Figure for a rule that draws one, else its Figures in the order of the
    rule's figures (figure_outputs); a generator draws each once the one before is saved, so
    that one figure is open at a time. ValueError when the counts differ."""
    from . import plotting

    files = figure_outputs(outputs)
    paths = list(files.values())
    drawn = 0
    for fig in [figures] if hasattr(figures, "savefig") else figures:
        if drawn == len(paths):
            raise ValueError(f"more figures drawn than the rule writes ({', '.join(files)})")
        plotting.save(fig, paths[drawn], dpi=dpi)
        drawn += 1
    if drawn != len(paths):
        raise ValueError(f"{drawn} figures drawn; the rule writes {len(paths)} "
                         f"({', '.join(files)})")
