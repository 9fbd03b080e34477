"""`saltpipe plan` against measured runs: the estimated wall time and per-rule job time
beside the measured ones (the run's wall time and the sums of its benchmark files).

    python benchmarks/plan_accuracy.py \
        --run ci   RUNDIR/ci   config/ci.yaml     66.2 \
        --run full RUNDIR/full config/config.yaml 111.7 \
        --run grid RUNDIR/grid sweep12.yaml 149.3 $(bash targets.sh)

Each --run is NAME WORKDIR CONFIG WALL [TARGET ...]: a run made from scratch with
`snakemake -d WORKDIR --cores N --configfile CONFIG [TARGET ...]`, which took WALL seconds.
The estimate uses the stored cost model (src/saltpipe/data/cost_model.yaml), never the
run's own benchmark files. `--fit NAME` first refits the stored model on that run's
benchmark files (and writes it): evaluate on the other runs, so that the comparison is not
made on the run it was fitted on.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import yaml

from saltpipe.plan import estimate as plan_estimate
from saltpipe.plan import model as cost_model
from saltpipe.plan.sizes import group_of
from saltpipe.report.cost import read_benchmarks


def measured_by_rule(workdir: Path) -> dict[str, tuple[int, float]]:
    """{rule: (jobs, seconds summed)} of a run's benchmark files."""
    files = sorted((workdir / "benchmarks" / "out").rglob("*.tsv"))
    return {rule: (len(jobs), sum(j[1] for j in jobs))
            for rule, jobs in read_benchmarks(files).items()}


def fit(workdir: Path, config: str, targets, note: str) -> cost_model.CostModel:
    """The stored model refitted on one run's benchmark files, written to DEFAULTS."""
    jobs, _, _ = plan_estimate.planned_jobs(targets, config)
    measured = plan_estimate.measured_jobs(jobs, workdir)
    stored = cost_model.load()
    # from the stored start-up constants only: no group of an earlier fit is kept
    clean = cost_model.CostModel({}, stored.default_start, stored.no_benchmark,
                                 stored.run_start, note)
    fitted = cost_model.calibrate(clean, measured, note)
    data = fitted.to_dict()
    header = ("# saltpipe plan's stored cost model (saltpipe.plan.model), fitted by "
              "benchmarks/plan_accuracy.py --fit\n# on one reference run; seconds, and "
              "seconds per million of each size of saltpipe.plan.sizes.FEATURES\n")
    cost_model.DEFAULTS.write_text(header + yaml.safe_dump(data, sort_keys=False))
    return fitted


def compare(name: str, workdir: Path, config: str, wall: float, targets, cores: int) -> None:
    est = plan_estimate.estimate(targets, config, cores, calibrate=False)
    measured = measured_by_rule(workdir)
    estimated = est.by_rule()
    total_measured = sum(s for _, s in measured.values())
    print(f"== {name}: {config} {' '.join(targets[:2])}{' ...' if len(targets) > 2 else ''}")
    print(f"wall on {cores} cores: estimated {est.wall:.1f} s, measured {wall:.1f} s, "
          f"ratio {est.wall / wall:.2f}")
    print(f"job time summed: estimated {est.total:.1f} s, measured {total_measured:.1f} s "
          f"(benchmark files), ratio {est.total / total_measured:.2f}")
    if est.fold_cases:
        print("grids from the analytical fold:", ", ".join(est.fold_cases))
    print(f"{'rule':<26} {'jobs est/meas':>13} {'est (s)':>8} {'meas (s)':>8} {'ratio':>6}")
    for rule in sorted(set(estimated) | set(measured),
                       key=lambda r: -measured.get(r, (0, estimated.get(r, (0, 0))[1]))[1]):
        n_e, s_e = estimated.get(rule, (0, 0.0))
        n_m, s_m = measured.get(rule, (0, 0.0))
        ratio = f"{s_e / s_m:.2f}" if s_m > 0 else ""
        print(f"{rule:<26} {n_e:>6}/{n_m:<6} {s_e:>8.1f} {s_m:>8.1f} {ratio:>6}"
              f"  {group_of(rule) if group_of(rule) != rule else ''}")
    print()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--run", nargs="+", action="append", required=True,
                        metavar="NAME WORKDIR CONFIG WALL [TARGET]",
                        help="a measured run (module docstring)")
    parser.add_argument("--cores", type=int, default=2, help="the cores the runs used")
    parser.add_argument("--fit", metavar="NAME", help="refit the stored model on this run first")
    args = parser.parse_args(argv)
    runs = {}
    for item in args.run:
        if len(item) < 4:
            parser.error(f"--run {' '.join(item)}: give NAME WORKDIR CONFIG WALL [TARGET ...]")
        runs[item[0]] = (Path(item[1]), item[2], float(item[3]), tuple(item[4:]))
    if args.fit:
        if args.fit not in runs:
            parser.error(f"--fit {args.fit}: not one of the runs ({', '.join(runs)})")
        workdir, config, _, targets = runs[args.fit]
        fit(workdir, config, targets,
            f"stored defaults fitted on the {args.fit} reference run ({Path(config).name}, "
            f"{args.cores} cores, NUMBA_NUM_THREADS=1, warm numba cache)")
    for name, (workdir, config, wall, targets) in runs.items():
        compare(name + (" (fitted on)" if name == args.fit else ""), workdir, config, wall,
                targets, args.cores)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
