"""The numerical PT family of one (St, Sh): continuation between the M = 0 ends through the
fold, the stability of every member, the cap sensitivity and the member at a given M.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize_scalar

from ..params import Flow, NumericOptions, ReboundLaw
from .analytic import STATUS_CONVERGED, STATUS_FAILED, STATUS_NO_TRANSPORT
from .analytic import critical_shields, family_ends
from .jump_map import member_jacobian
from .member import member_quantities, solve_member
from .model import STATUS_NEGATIVE_FLUX, STATUS_UNPHYSICAL, MemberSolution
from .stability import classify

@dataclass
class NumericFamily:
    """The numerical PT family of one (St, Sh): members along w, fold, stability."""

    flow: Flow
    law: ReboundLaw
    status: int
    message: str
    members: list = field(default_factory=list)
    scalars: dict = field(default_factory=dict)
    wall_time: float = 0.0


def numeric_family(flow: Flow, law: ReboundLaw, options: NumericOptions = NumericOptions(),
                   progress=None) -> NumericFamily:
    """Trace the numerical PT family between its M = 0 ends (exact angle, undisturbed
    fluid), through the fold, with a collocation solve per member warm-started from its
    neighbour, the fold refined by Brent's method on M(w), and stability per member."""
    start = time.perf_counter()
    threshold = critical_shields(flow.St, law, small_angle=False)
    scalars = {"critical_shields": threshold.critical_shields,
               "critical_rebound_vy": threshold.rebound_vy}
    if threshold.status != 0:
        return NumericFamily(flow, law, STATUS_FAILED, threshold.message, scalars=scalars)
    if flow.Sh <= threshold.critical_shields:
        return NumericFamily(flow, law, STATUS_NO_TRANSPORT,
                             f"Sh = {flow.Sh:g} is not above the transport threshold of the "
                             f"numerical PT, Sh_c(St = {flow.St:g}) = {threshold.critical_shields:.6g}",
                             scalars=scalars)
    ends = family_ends(flow, law, threshold.rebound_vy, small_angle=False)
    if ends is None:
        return NumericFamily(flow, law, STATUS_FAILED, "family ends not found", scalars=scalars)
    w_lo, w_hi = ends
    n = options.members
    unit = 0.5 * (1.0 - np.cos(np.pi * np.arange(n) / (n - 1)))
    grid = w_hi - (w_hi - w_lo) * unit    # from the stable end towards the low-w end
    solved, guess = {}, None
    for k, w in enumerate(grid):
        member = solve_member(float(w), flow, law, options, guess)
        if not member.converged and guess is not None:
            member = solve_member(float(w), flow, law, options, None)
        _check_physical(member, options)
        solved[float(w)] = member
        if member.converged:
            guess = member
        if progress is not None:
            progress(k + 1, n, member)

    def hold_up_of(w):
        nearest = min((m for m in solved.values() if m.converged), key=lambda m: abs(m.w - w))
        m = solve_member(float(w), flow, law, options, nearest)
        _check_physical(m, options)
        solved[float(w)] = m
        return -(m.vertical_flux * m.geometry.flight_time) if m.converged else np.inf

    converged = [m for m in solved.values() if m.converged]
    if not converged:
        return NumericFamily(flow, law, STATUS_FAILED, "no member converged", scalars=scalars,
                             wall_time=time.perf_counter() - start)
    best = max(converged, key=lambda m: m.vertical_flux * m.geometry.flight_time)
    i = int(np.argmin(np.abs(grid - best.w)))
    lo, hi = grid[min(i + 1, n - 1)], grid[max(i - 1, 0)]
    fold = minimize_scalar(hold_up_of, bounds=(min(lo, hi), max(lo, hi)), method="bounded",
                           options={"xatol": 1e-10 * best.w})
    members = sorted(solved.values(), key=lambda m: m.w)
    rounding = 1e-6 * max(-fold.fun, 0.0) + 1e-10      # of M, near an M = 0 end (Phi = 0)
    for m in members:
        if m.converged and m.vertical_flux < 0.0:
            if m.vertical_flux * m.geometry.flight_time >= -rounding:
                m.vertical_flux, m.clamped = 0.0, True
            else:
                m.status = STATUS_NEGATIVE_FLUX
                m.message = (f"Phi = {m.vertical_flux:.3g} < 0: the solver found another solution "
                             "of the equations, with no meaning as a trajectory")
    fold_member = solved[float(fold.x)]
    ends_hold_up = [m.vertical_flux * m.geometry.flight_time if m.converged else np.nan
                    for m in (members[0], members[-1])]
    scalars.update(low_end_hold_up=ends_hold_up[0], high_end_hold_up=ends_hold_up[1])
    unphysical = sum(1 for m in members if m.status == STATUS_UNPHYSICAL)
    negative = sum(1 for m in members if m.status == STATUS_NEGATIVE_FLUX)
    notes = []
    if unphysical:
        notes.append(f"{unphysical} members with c(0) above the cap {options.concentration_cap:g}")
    if negative:
        notes.append(f"{negative} members with Phi < 0 (another solution of the equations)")
    if not members[0].converged:
        notes.append(f"no trajectory at the low-w end: {members[0].message}")
    elif not abs(ends_hold_up[0]) <= rounding:
        notes.append(f"M = {ends_hold_up[0]:.3g} at the low-w end, not 0: the continuation "
                     "followed another solution there")
    if not -fold.fun > 0:
        notes.append("M has no positive interior maximum")
    scalars.update(rebound_vy_min=w_lo, rebound_vy_max=w_hi, fold_rebound_vy=float(fold.x),
                   fold_hold_up=float(-fold.fun),
                   fold_flux=member_quantities(fold_member, flow)["flux"] if fold_member.converged else np.nan)
    message = "converged" + (" with warnings: " + "; ".join(notes) if notes else "")
    return NumericFamily(flow, law, STATUS_CONVERGED, message, members, scalars,
                         time.perf_counter() - start)


def _check_physical(member: MemberSolution, options: NumericOptions) -> None:
    """Mark a converged member whose bed concentration reaches the cap: the PT model (and
    the cap of 1/(1 - c)) has no meaning there."""
    if not member.converged:
        return
    geo = member.geometry
    c_bed = member.vertical_flux * (1.0 / geo.w - 1.0 / float(geo.boundary["impact_vy"]))
    if c_bed >= options.concentration_cap:
        member.status = STATUS_UNPHYSICAL
        member.message = f"c(0) = {c_bed:.3g} reaches the cap c_max = {options.concentration_cap:g}"


def family_stability(family: NumericFamily, options: NumericOptions, progress=None) -> dict:
    """Jacobian, eigenvalues and stable flag of every converged member of the numerical jump
    map at fixed M, and the w where the largest |eigenvalue| crosses 1.

    A member solved by collocation gets the implicit Jacobian of its own discrete solution
    (implicit_jacobian, no re-solve); every step_check_every-th is checked against central
    differences of re-solves. A member solved by shooting has no collocation solution and
    gets central differences, checked by halving their step (member_jacobian).
    jacobian_step_check is the check's jacobian_discrepancy, NaN where not checked."""
    n = len(family.members)
    out = {"jacobian": np.full((n, 2, 2), np.nan), "eigenvalues": np.full((n, 2), np.nan, complex),
           "max_abs_eigenvalue": np.full(n, np.nan), "stable": np.zeros(n, np.int8),
           "jacobian_step_check": np.full(n, np.nan),
           "stability_status": np.array([STATUS_CONVERGED if m.converged else STATUS_FAILED
                                         for m in family.members], np.int8)}
    flow, law = family.flow, family.law
    for i, m in enumerate(family.members):
        if not m.converged:
            continue
        checked = i % options.step_check_every == 0
        jac, check = member_jacobian(m, flow, law, options, checked)
        if not np.all(np.isfinite(jac)):
            out["stability_status"][i] = STATUS_FAILED
            continue
        eig, max_abs, stable = classify(jac)
        out["jacobian"][i], out["eigenvalues"][i] = jac, eig
        out["max_abs_eigenvalue"][i], out["stable"][i] = max_abs, stable
        out["jacobian_step_check"][i] = check
        if progress is not None:
            progress(i + 1, n, m)
    w = np.array([m.w for m in family.members])
    margin = out["max_abs_eigenvalue"] - 1.0
    ok = np.isfinite(margin)
    crossings = np.flatnonzero(np.diff(np.sign(margin[ok])) != 0)
    boundary = np.nan
    if crossings.size >= 1:
        wk, mk = w[ok], margin[ok]
        k = int(crossings[0])
        boundary = float(wk[k] - mk[k] * (wk[k + 1] - wk[k]) / (mk[k + 1] - mk[k]))
    out["stability_boundary_rebound_vy"] = boundary
    out["stability_changes"] = int(crossings.size)
    return out


def cap_sensitivity(family: NumericFamily, options: NumericOptions) -> tuple[np.ndarray, np.ndarray]:
    """Relative change of M and Q when c_max goes from concentration_cap to
    cap_alternative, on every cap_check_every-th member (NaN elsewhere)."""
    n = len(family.members)
    dm, dq = np.full(n, np.nan), np.full(n, np.nan)
    for i, m in enumerate(family.members):
        if i % options.cap_check_every or not m.converged or m.vertical_flux <= 0:
            continue
        alt = solve_member(m.w, family.flow, family.law, options, m, cap=options.cap_alternative)
        if alt.converged:
            a, b = member_quantities(m, family.flow), member_quantities(alt, family.flow)
            dm[i] = b["hold_up"] / a["hold_up"] - 1.0
            dq[i] = b["flux"] / a["flux"] - 1.0
    return dm, dq


def member_at_hold_up(family: NumericFamily, hold_up: float, options: NumericOptions):
    """The stable-branch member (w above the fold) whose M equals hold_up, by Brent's
    method on M(w); None if hold_up exceeds the fold's M."""
    from scipy.optimize import brentq

    w_fold = family.scalars["fold_rebound_vy"]
    if not 0 < hold_up < family.scalars["fold_hold_up"]:
        return None
    branch = [m for m in family.members if m.converged and m.w >= w_fold]
    cache = {}

    def excess(w):
        near = min(branch, key=lambda m: abs(m.w - w))
        # (at the neighbour's tolerance: one M(w) for the whole search, and no strict
        # attempt that fails near an M = 0 end, 0.2 s each at St >= 200)
        m = solve_member(float(w), family.flow, family.law, options, near, guess_tolerance=True)
        cache[float(w)] = m
        return m.vertical_flux * m.geometry.flight_time - hold_up if m.converged else np.nan

    ms = np.array([m.vertical_flux * m.geometry.flight_time for m in branch])
    ws = np.array([m.w for m in branch])
    above = np.flatnonzero(ms >= hold_up)
    if above.size == 0 or above[-1] + 1 >= ws.size:
        return None
    k = int(above[-1])
    w = brentq(excess, ws[k], ws[k + 1], xtol=1e-12 * ws[k], rtol=1e-13)
    return cache.get(float(w)) or solve_member(float(w), family.flow, family.law, options,
                                               branch[k], guess_tolerance=True)
