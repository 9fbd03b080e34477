"""Benchmark of the numerical PT: one full family (members + fold search) with its
stability, St = 100, Sh = 0.05, paper's rebound law, one core.

    python benchmarks/pt_numeric.py [--members 101] [--repeats 3]

Target (issue 4): under 10 s for at least 100 members plus the fold search, with stability.
"""
from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from saltpipe.params import PAPER_REBOUND_LAW, Flow
from saltpipe.pt import numeric


def main(members: int, repeats: int) -> None:
    flow = Flow(100.0, 0.05)
    options = numeric.NumericOptions(members=members)
    fam_times, stab_times = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        family = numeric.numeric_family(flow, PAPER_REBOUND_LAW, options)
        fam_times.append(time.perf_counter() - start)
        start = time.perf_counter()
        stability = numeric.family_stability(family, options)
        stab_times.append(time.perf_counter() - start)
    n = len(family.members)
    failed = sum(1 for m in family.members if not m.converged)
    relaxed = sum(1 for m in family.members if m.converged and m.message != "converged")
    fam, stab = statistics.median(fam_times), statistics.median(stab_times)
    s = family.scalars
    print(f"numerical PT St=100 Sh=0.05: {n} members ({failed} failed, {relaxed} at relaxed "
          f"tolerance or by shooting), fold M = {s['fold_hold_up']:.6g} at w = {s['fold_rebound_vy']:.6g}")
    print(f"  family + fold search: median {fam:.2f} s ({n / fam:.0f} members/s; {repeats} runs)")
    print(f"  stability (central differences, 4 map solves per member, step check on every "
          f"{options.step_check_every}th): median {stab:.2f} s")
    print(f"  total {fam + stab:.2f} s (target 10 s)")
    check = stability["jacobian_step_check"]
    print(f"  stability boundary w = {stability['stability_boundary_rebound_vy']:.6g} "
          f"(fold {s['fold_rebound_vy']:.6g}); Jacobian step check max {np.nanmax(check):.1e}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--members", type=int, default=101)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    main(args.members, args.repeats)
