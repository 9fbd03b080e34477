"""Benchmark of the numerical PT, one core.

    python benchmarks/pt_numeric.py [--members 101] [--repeats 3]
    python benchmarks/pt_numeric.py --table [--St 20 50 ...] [--factors 1.001 1.5 ...]
                                    [--save FILE.npz] [--compare FILE.npz]

Without --table: one full family (members + fold search) with its stability, St = 100,
Sh = 0.05, the paper's rebound law (target, issue 4: under 10 s for at least 100 members
plus the fold search, with stability; the main case's pt_numeric job, issue 26: <= 4 s).

--table: the cost across the map (issue 26: <= 8 s a case), St x Sh/Sh_c with Sh_c the
numerical PT's threshold: per case the family (members + fold), its stability and the
1/(1 - c) cap check, timed separately, with the members' solver classes (strict tolerance,
relaxed, shooting, failed) and the largest mesh of a strictly converged member. --save
writes every case's members (w, M, Q, |lambda|) and fold; --compare reads such a file
(made by another build, e.g. the baseline) and prints the largest relative differences:
the fold's M, and the members' M, Q and |lambda| (over max(|lambda|, 1)) at the same w.
"""
from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from saltpipe.params import PAPER_REBOUND_LAW, Flow
from saltpipe.pt import numeric
from saltpipe.pt.analytic import critical_shields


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
    print(f"  stability (the implicit Jacobian of each member's collocation solution, checked by "
          f"central differences of re-solves on every {options.step_check_every}th): median {stab:.2f} s")
    print(f"  total {fam + stab:.2f} s (target 10 s)")
    check = stability["jacobian_step_check"]
    print(f"  stability boundary w = {stability['stability_boundary_rebound_vy']:.6g} "
          f"(fold {s['fold_rebound_vy']:.6g}); Jacobian check max {np.nanmax(check):.1e}")


def _case(St: float, factor: float, options) -> dict:
    """One case of the table: timings, solver classes and the members."""
    law = PAPER_REBOUND_LAW
    threshold = critical_shields(St, law, small_angle=False).critical_shields
    flow = Flow(St, factor * threshold)
    start = time.perf_counter()
    family = numeric.numeric_family(flow, law, options)
    t_family = time.perf_counter() - start
    row = {"St": St, "factor": factor, "Sh": flow.Sh, "family": t_family, "stability": 0.0,
           "cap": 0.0, "members": len(family.members), "status": family.status}
    if family.status != numeric.STATUS_CONVERGED:
        return row | {"w": np.empty(0), "M": np.empty(0), "Q": np.empty(0),
                      "eig": np.empty(0), "fold": np.nan}
    start = time.perf_counter()
    stability = numeric.family_stability(family, options)
    row["stability"] = time.perf_counter() - start
    start = time.perf_counter()
    numeric.cap_sensitivity(family, options)
    row["cap"] = time.perf_counter() - start
    ms = family.members
    strict = [m for m in ms if m.converged and m.message == "converged"]
    row.update(
        strict=len(strict), relaxed=sum(m.converged and m.message.startswith("converged at") for m in ms),
        shooting=sum(m.converged and "shooting" in m.message for m in ms),
        failed=sum(not m.converged for m in ms),
        strict_nodes=max((m.nodes for m in strict), default=0),
        w=np.array([m.w for m in ms]),
        M=np.array([m.vertical_flux * m.geometry.flight_time if m.converged else np.nan for m in ms]),
        Q=np.array([numeric.member_quantities(m, flow)["flux"] if m.converged else np.nan for m in ms]),
        eig=np.asarray(stability["max_abs_eigenvalue"]), fold=family.scalars["fold_hold_up"])
    return row


def _relative(a, b):
    """The largest relative difference, against the reference's largest value times 1e-9
    where that is larger (an M = 0 end, whose M is 0 to round-off)."""
    a, b = np.atleast_1d(np.asarray(a, float)), np.atleast_1d(np.asarray(b, float))
    ok = np.isfinite(a) & np.isfinite(b)
    if not ok.any():
        return np.nan
    floor = max(1e-9 * float(np.max(np.abs(b[ok]))), 1e-300)
    return float(np.max(np.abs(a[ok] - b[ok]) / np.maximum(np.abs(b[ok]), floor)))


def table(St_values, factors, options, save=None, compare=None) -> None:
    reference = dict(np.load(compare, allow_pickle=True)) if compare else {}
    saved = {}
    print(f"numerical PT across the map, one core ({options.members} members a case)")
    print("   St  Sh/Sh_c        Sh  members strict relaxed shoot failed  nodes  family  stab.   cap  total"
          + ("   dM_fold   dM_mem   dQ_mem dlam_mem" if compare else ""))
    totals = []
    for St in St_values:
        for factor in factors:
            r = _case(St, factor, options)
            total = r["family"] + r["stability"] + r["cap"]
            totals.append(total)
            key = f"{St:g}_{factor:g}"
            saved[key] = np.array([r["w"], r["M"], r["Q"], r["eig"]]) if r["w"].size else np.empty((4, 0))
            saved[key + "_fold"] = np.array(r["fold"])
            line = (f"{St:5g} {factor:8g} {r['Sh']:9.4g} {r['members']:8d} {r.get('strict', 0):6d} "
                    f"{r.get('relaxed', 0):7d} {r.get('shooting', 0):5d} {r.get('failed', 0):6d} "
                    f"{r.get('strict_nodes', 0):6d} {r['family']:7.2f} {r['stability']:6.2f} "
                    f"{r['cap']:5.2f} {total:6.2f}")
            if compare and key in reference:
                # the members at the w both have (the grid's; the fold search's may differ)
                ref, new = reference[key], saved[key]
                _, i, j = np.intersect1d(new[0], ref[0], return_indices=True)
                diffs = [_relative(r["fold"], reference[key + "_fold"])]
                diffs += [_relative(new[k][i], ref[k][j]) for k in (1, 2)]
                # |lambda| against max(|lambda|, 1), the scale of the stability verdict
                lam = np.abs(new[3][i] - ref[3][j]) / np.maximum(np.abs(ref[3][j]), 1.0)
                diffs.append(float(np.nanmax(lam)) if np.isfinite(lam).any() else np.nan)
                line += "  " + " ".join(f"{d:8.1e}" for d in diffs)
            print(line, flush=True)
    print(f"total {sum(totals):.1f} s over {len(totals)} cases; median {statistics.median(totals):.2f} s, "
          f"largest {max(totals):.2f} s (target <= 8 s a case)")
    if save:
        np.savez(save, **saved)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--members", type=int, default=101)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--table", action="store_true", help="the cost across the (St, Sh/Sh_c) map")
    parser.add_argument("--St", type=float, nargs="+", default=[20, 50, 100, 200, 400, 1000])
    parser.add_argument("--factors", type=float, nargs="+", default=[1.001, 1.5, 3, 10, 30, 120])
    parser.add_argument("--save", help="write the members to this .npz")
    parser.add_argument("--compare", help="an .npz of another build to compare with")
    args = parser.parse_args()
    if args.table:
        table(args.St, args.factors, numeric.NumericOptions(members=args.members), args.save,
              args.compare)
    else:
        main(args.members, args.repeats)
