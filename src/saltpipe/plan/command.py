"""`saltpipe plan`: what a run will cost before it runs.

    saltpipe plan [--configfile X] [--cores N] [--benchmarks DIR] [--defaults] [TARGET ...]

prints, per rule, its jobs and their estimated time summed, then the estimated wall time on
N cores (a list schedule over the DAG's dependencies: saltpipe.plan.schedule), the critical
path, where the cost model's numbers came from (the stored defaults, or the benchmark files
of the last run) and which DC grids were filled in from the analytical PT's fold.
"""
from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("targets", nargs="*", metavar="TARGET",
                        help="files or rules to plan for, as snakemake's (default: rule all)")
    parser.add_argument("--configfile", help="the config (default config/config.yaml)")
    parser.add_argument("--cores", type=int, default=2,
                        help="cores the run will use, one job each (default 2)")
    parser.add_argument("--benchmarks", metavar="DIR",
                        help="the last run's working directory, whose benchmarks/out/ files "
                             "calibrate the model (default: the current directory when it "
                             "has them)")
    parser.add_argument("--defaults", action="store_true",
                        help="use the stored cost model, ignore any benchmark files")


def _seconds(x: float) -> str:
    return f"{x:.1f}" if x < 600 else f"{x / 60:.1f} min"


def report(est) -> str:
    """The printed table and lines of an Estimate."""
    rows = est.by_rule()
    width = max([len("rule")] + [len(r) for r in rows])
    lines = [f"{'rule':<{width}}  {'jobs':>5}  {'job time (s)':>12}"]
    for rule, (n, seconds) in rows.items():
        lines.append(f"{rule:<{width}}  {n:>5}  {_seconds(seconds):>12}")
    lines.append(f"{'total':<{width}}  {len(est.jobs):>5}  {_seconds(est.total):>12}")
    lines.append("")
    lines.append(f"estimated wall time on {est.cores} core{'s' if est.cores > 1 else ''}: "
                 f"{_seconds(est.wall)} s (critical path {_seconds(est.critical_path)} s, "
                 f"job time / cores {_seconds(est.total / est.cores)} s)")
    lines.append(f"cost model: {est.model.source}")
    for case, fold in est.fold_cases.items():
        lines.append(f"DC grid of {case}: fractions of the analytical PT's fold M_max = "
                     f"{fold:.3g} (paper's law), not the numerical PT's: resolved after "
                     "pt_numeric")
    lines.extend(f"note: {n}" for n in est.notes)
    return "\n".join(lines)


def run(args) -> int:
    from .estimate import estimate

    if args.cores < 1:
        raise SystemExit(f"saltpipe plan: --cores {args.cores}: at least 1")
    est = estimate(tuple(args.targets), args.configfile, args.cores, args.benchmarks,
                   calibrate=not args.defaults)
    print(report(est))
    return 0
