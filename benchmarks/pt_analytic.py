"""Benchmark of the analytical PT stage: one family of 400 members with stability, and
Sh_c for 200 values of St. Prints work, wall time (median of repeats) and accuracy.

    python benchmarks/pt_analytic.py [--repeats 7]

Target (issue 2): under 1 s each on one core.
"""
from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from saltpipe.params import PAPER_REBOUND_LAW, AnalyticFamilyOptions, Flow
from saltpipe.pt.analytic import analytic_family, critical_shields_table


def timed(fun, repeats):
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = fun()
        times.append(time.perf_counter() - start)
    return result, statistics.median(times), min(times), max(times)


def main(repeats: int) -> None:
    flow, law = Flow(100.0, 0.05), PAPER_REBOUND_LAW
    family, med, lo, hi = timed(
        lambda: analytic_family(flow, law, AnalyticFamilyOptions(members=400)), repeats)
    s, m = family.scalars, family.members
    print(f"family St=100 Sh=0.05: {len(m['rebound_vy'])} members with closed-form and "
          f"finite-difference Jacobians")
    print(f"  wall time  median {med * 1e3:.1f} ms  (min {lo * 1e3:.1f}, max {hi * 1e3:.1f}; {repeats} runs)")
    print(f"  throughput {len(m['rebound_vy']) / med:.0f} members/s")
    print(f"  accuracy   |J_closed - J_fd|/|J| max {np.max(m['jacobian_fd_discrepancy']):.2e}; "
          f"|w_stability - w_fold|/w_fold {abs(s['stability_boundary_rebound_vy'] / s['fold_rebound_vy'] - 1):.2e}")
    St = np.geomspace(10.0, 1000.0, 200)
    table, med, lo, hi = timed(lambda: critical_shields_table(St, law), repeats)
    scaled = table["critical_shields"] * St**2
    print(f"critical Shields number for {St.size} St values (each its own scan and Brent search)")
    print(f"  wall time  median {med * 1e3:.1f} ms  (min {lo * 1e3:.1f}, max {hi * 1e3:.1f}; {repeats} runs)")
    print(f"  throughput {St.size / med:.0f} St/s")
    print(f"  accuracy   Sh_c St^2 = {np.mean(scaled):.10g}, spread {np.ptp(scaled) / np.mean(scaled):.1e} (relative)")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    main(parser.parse_args().repeats)
