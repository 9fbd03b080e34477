"""Studies of the numerical PT: its error against cost (tolerances, meshes, shooting) and
the extreme cases (near the threshold and far above it).
"""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from ..params import Flow, NumericOptions, ReboundLaw
from .analytic import STATUS_CONVERGED, critical_shields
from .family import numeric_family
from .jump_map import member_jacobian
from .member import member_quantities, shoot_member, solve_member
from .model import MemberSolution
from .stability import classify

def convergence_study(flow: Flow, law: ReboundLaw, options: NumericOptions, tolerances,
                      node_counts, shooting_rtols, w_stable: float, w_fold: float,
                      progress=None) -> dict:
    """Relative error of M and Q against the finest setting (shooting at the smallest
    rtol), with wall time, for a stable-branch member and one at the fold: collocation
    over tolerance x initial nodes, shooting over rtol; progress(done, total) after each
    setting, if given. Returns arrays keyed by name."""
    rows = []
    total = 2 * (len(tolerances) * len(node_counts) + len(shooting_rtols))
    for label, w in (("stable", w_stable), ("fold", w_fold)):
        base = solve_member(w, flow, law, options)
        if not base.converged:
            continue
        reference = shoot_member(w, flow, law, replace(options, shooting_rtol=min(shooting_rtols)),
                                 perturbed(base))
        ref = member_quantities(reference, flow)
        for tol in tolerances:
            for nodes in node_counts:
                opts = replace(options, tolerance=tol, initial_nodes=nodes)
                times, m = [], None
                for _ in range(3):
                    m = solve_member(w, flow, law, opts)
                    times.append(m.wall_time)
                rows.append(_convergence_row(label, w, "collocation", tol, nodes, m, ref, flow,
                                             float(np.median(times))))
                if progress is not None:
                    progress(len(rows), total)
        for rtol in shooting_rtols:   # (the smallest rtol is the reference, solved once)
            m = reference if rtol == min(shooting_rtols) else shoot_member(
                w, flow, law, replace(options, shooting_rtol=rtol), perturbed(base))
            rows.append(_convergence_row(label, w, "shooting", rtol, 0, m, ref, flow, m.wall_time))
            if progress is not None:
                progress(len(rows), total)
    return {k: np.array([r[k] for r in rows]) for k in rows[0]} if rows else {}


def perturbed(member: MemberSolution, factor: float = 1e-3) -> MemberSolution:
    """A copy of a member with Phi and the profiles scaled by 1 + factor: a starting guess
    for shooting that does not already carry the collocation's answer."""
    return MemberSolution(member.w, member.status, "perturbed guess",
                          member.vertical_flux * (1 + factor), member.sigma,
                          member.state * (1 + factor), member.geometry)


def _convergence_row(label, w, method, tol, nodes, member, ref, flow, wall):
    q = member_quantities(member, flow) if member.converged else None
    err = (lambda k: abs(q[k] / ref[k] - 1.0)) if q else (lambda k: np.nan)
    return {"member": label, "rebound_vy": w, "method": method, "tolerance": tol,
            "initial_nodes": nodes, "hold_up_error": err("hold_up"), "flux_error": err("flux"),
            "wall_time": wall, "solver_nodes": member.nodes, "status": member.status}


def extreme_cases(law: ReboundLaw, options: NumericOptions, St_values, factors, near_threshold: float,
                  progress=None):
    """Stiff and extreme cases of the numerical PT, each converged or with a status:
    Sh = factor x Sh_c(St) for each St and factor (near_threshold is the factor just above
    1, where the family shrinks to a point), and in each family the member at the fold and
    the one at the low-w end (H < 1 d there). Returns rows of a table."""
    rows = []
    for St in St_values:
        threshold = critical_shields(float(St), law, small_angle=False)
        for factor in (near_threshold, *factors):
            flow = Flow(float(St), float(factor * threshold.critical_shields))
            start = time.perf_counter()
            # (11 members: with 7 or 9 the continuation at 10 Sh_c, St = 100, no longer
            # leaves the M = 0 end, and the warning this study exists to show is lost)
            fam = numeric_family(flow, law, replace(options, members=11, step_check_every=1000,
                                                    cap_check_every=1000))
            wall = time.perf_counter() - start
            row = {"St": float(St), "Sh": flow.Sh, "shields_factor": float(factor),
                   "status": fam.status, "outcome": fam.message, "wall_time": wall,
                   "members_failed": sum(1 for m in fam.members if not m.converged),
                   "fold_hold_up": fam.scalars.get("fold_hold_up", np.nan),
                   "low_end_jump_height": np.nan, "fold_max_abs_eigenvalue": np.nan,
                   "low_end_max_abs_eigenvalue": np.nan}
            if fam.status == STATUS_CONVERGED:
                good = [m for m in fam.members if m.converged]
                low = good[0]
                fold = min(good, key=lambda m: abs(m.w - fam.scalars["fold_rebound_vy"]))
                row["low_end_jump_height"] = low.geometry.height
                for name, m in (("fold", fold), ("low_end", low)):
                    jac, _ = member_jacobian(m, flow, law, options)
                    if np.all(np.isfinite(jac)):
                        row[f"{name}_max_abs_eigenvalue"] = float(classify(jac)[1])
                failed = row["members_failed"]
                row["outcome"] = fam.message + (f"; {failed} members failed" if failed else "")
            rows.append(row)
            if progress is not None:
                progress(len(rows), len(St_values) * (1 + len(factors)))
    return rows
