"""The estimate of a run: its jobs (saltpipe.workflow.scheduled_jobs, the forced DAG), each
job's seconds (saltpipe.plan.model), the grids known only after a checkpoint filled in from
the analytical PT, and the wall time on N cores (saltpipe.plan.schedule).

A DC grid given as fold_fractions is resolved by checkpoint dc_grid once the case's
numerical PT has run: the DAG Snakemake builds before that holds the checkpoint but none of
the grid's runs. The estimate adds them, at the fractions of the analytical PT's fold
(paper's rebound law), each needing its case's dc_grid job and needed by its dc_case job,
and names those cases. Runs of the threshold study beyond its first step are also known
only after its checkpoints; they are not added (the estimate says so when it is on).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from . import model as cost_model
from .schedule import critical_path, list_schedule
from .sizes import Sizer, group_of


@dataclass
class Job:
    """One job of the estimate."""
    rule: str
    wildcards: dict
    benchmark: str | None
    needs: tuple[int, ...]
    size: tuple[float, ...] = ()
    seconds: float = 0.0
    from_fold: bool = False     # added from the analytical fold (module docstring)


@dataclass
class Estimate:
    """A run's estimate: its jobs, the wall time on `cores` and what it rests on."""
    jobs: list[Job]
    cores: int
    wall: float
    critical_path: float
    model: cost_model.CostModel
    fold_cases: dict[str, float] = field(default_factory=dict)   # case -> analytical M_max
    notes: list[str] = field(default_factory=list)

    @property
    def total(self) -> float:
        return sum(j.seconds for j in self.jobs)

    def by_rule(self) -> dict[str, tuple[int, float]]:
        """{rule: (jobs, estimated seconds summed)}, largest first."""
        out: dict[str, list] = {}
        for j in self.jobs:
            row = out.setdefault(j.rule, [0, 0.0])
            row[0] += 1
            row[1] += j.seconds
        return {r: (n, s) for r, (n, s) in sorted(out.items(), key=lambda kv: -kv[1][1])}


def read_config(configfile=None) -> dict:
    """The validated config of a run (config/config.yaml beside the Snakefile by default)."""
    from .. import load_config
    from ..workflow import SNAKEFILE

    return load_config(configfile or SNAKEFILE.parent / "config" / "config.yaml")


def fold_jobs(jobs: list[Job], config: dict, sizer: Sizer) -> dict[str, float]:
    """Add to `jobs` the DC runs of the grids given as fold_fractions (module docstring);
    returns {case: the analytical fold M_max used}."""
    from .. import targets
    from ..grids import fold_grid, number_name

    _, folds = targets.dc_grids(config)
    used = {}
    for case, spec in folds.items():
        if any(j.rule == "dc_run" and j.wildcards.get("case") == case for j in jobs):
            continue     # already in the DAG (its checkpoint has run)
        checkpoint = [i for i, j in enumerate(jobs)
                      if j.rule == "dc_grid" and j.wildcards.get("case") == case]
        if not checkpoint:
            continue     # the targets need nothing of this case's grid
        entry = targets.case_entry(config, case)
        fold = sizer.fold_hold_up(entry["St"], entry["Sh"])
        used[case] = float("nan") if fold is None else fold
        added = []
        for m in fold_grid(spec, used[case]):
            added.append(len(jobs))
            jobs.append(Job("dc_run", {"case": case, "value": number_name(m)}, None,
                            tuple(checkpoint), from_fold=True))
        for j in jobs:
            if j.rule == "dc_case" and j.wildcards.get("case") == case:
                j.needs = tuple(sorted(set(j.needs) | set(added)))
    return used


def measured_jobs(jobs: list[Job], workdir) -> list[tuple[str, tuple, float]]:
    """(group, size, seconds) of the jobs whose benchmark file is under workdir
    (saltpipe.report.cost.read_benchmarks reads them; the last line of each)."""
    from ..report.cost import read_benchmarks

    workdir = Path(workdir)
    rows = []
    for j in jobs:
        if j.benchmark is None:
            continue
        found = read_benchmarks([workdir / j.benchmark])
        for entries in found.values():
            for _, seconds, _, _ in entries:
                if seconds == seconds:      # not NaN
                    rows.append((group_of(j.rule), j.size, seconds))
    return rows


def benchmark_dir(given=None) -> Path | None:
    """The working directory of the last run: `given` (a run's directory, or its
    benchmarks/ or benchmarks/out/ folder), else the current directory if it holds
    benchmarks/out; None if there is none."""
    if given is None:
        return Path(".") if Path("benchmarks/out").is_dir() else None
    path = Path(given)
    for _ in range(3):    # the run, its benchmarks/ or its benchmarks/out/
        if (path / "benchmarks" / "out").is_dir():
            return path
        path = path.parent
    raise FileNotFoundError(f"--benchmarks {given}: no benchmarks/out/ folder in it or "
                            "above it (give the last run's working directory)")


def planned_jobs(targets=(), configfile=None) -> tuple[list[Job], dict, dict]:
    """(the jobs of the forced DAG of targets with their sizes, fold grids added; the
    validated config; {case: the analytical fold used})."""
    from ..workflow import scheduled_jobs

    config = read_config(configfile)
    sizer = Sizer(config)
    jobs = [Job(s.rule, dict(s.wildcards), s.benchmark, tuple(s.needs))
            for s in scheduled_jobs(targets, configfile)]
    folds = fold_jobs(jobs, config, sizer)
    for j in jobs:
        j.size = sizer.size(j.rule, j.wildcards)
    return jobs, config, folds


def estimate(targets=(), configfile=None, cores: int = 2, benchmarks=None,
             calibrate: bool = True, model=None) -> Estimate:
    """The estimate of `snakemake --cores N [TARGET ...] [--configfile X]` from scratch.

    benchmarks: the last run's working directory (benchmark_dir); with calibrate, the
    model is refitted on its benchmark files of this plan's jobs. model: a CostModel to
    start from (default: the stored one)."""
    jobs, config, folds = planned_jobs(targets, configfile)
    chosen = cost_model.load() if model is None else model
    workdir = benchmark_dir(benchmarks) if calibrate else None
    if workdir is not None:
        measured = measured_jobs(jobs, workdir)
        if measured:
            chosen = cost_model.calibrate(
                chosen, measured, f"{len(measured)} benchmark files under "
                                  f"{(workdir / 'benchmarks' / 'out').resolve()}")
    for j in jobs:
        j.seconds = chosen.seconds(group_of(j.rule), j.size)
    durations = [j.seconds for j in jobs]
    needs = [j.needs for j in jobs]
    length, _ = list_schedule(durations, needs, cores)
    notes = []
    if config["studies"]["threshold"]["run"]:
        notes.append("the threshold study's runs after its first step are known only once "
                     "its checkpoints have run: not counted")
    return Estimate(jobs, cores, chosen.run_start + length,
                    chosen.run_start + critical_path(durations, needs), chosen, folds, notes)
