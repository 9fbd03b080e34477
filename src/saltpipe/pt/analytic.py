"""Approximate analytical solution of the PT model (paper §2.2, Appendix A and C).

All particles follow one periodic trajectory, parametrised by its vertical rebound
velocity w = xi_y+(0). The fluid profile is taken linear, U(y) = G y with G = U(H)/H, and
the impact angle small, sin(theta) ~ tan(theta), read consistently in (A9)-(A10) and in
the jump map (B1) so that every member is an exact fixed point of that map.

Given w (and St through C_D = 18/St), with beta = C_D w, tau = C_D t_f, E = exp(-tau):

    t_f, t_M, H                    (A4)-(A6), exact
    xi_y-(0) = w - t_f             (A7)
    e_y = w / (t_f - w)            (A8)
    sin(theta) = (a_y/(e_y + b_y))^2, xi_x-(0) = -xi_y-(0)/sin(theta)   (A9)-(A10)
    |xi+(0)| = (a - b sin theta)|xi-(0)|, xi_x+(0) = sqrt(|xi+|^2 - w^2)  (A11)-(A14)
    G = (xi_x-(0) - xi_x+(0) E) / P(t_f)      (A18, corrected: docs/numerics.md)
    L = x(t_f)                                (A20)
    S(0) = G / St                             (A21)

The trajectory does not depend on Sh. The Shields number enters through the particle
shear stress at the bed s(0) = Sh - S(0) (A22), which fixes the vertical mass flux
Phi = c+(0) w = s(0) / (xi_x-(0) - xi_x+(0)) (A23), the flux Q = Phi L (A24) and the
hold-up M = Phi t_f (A25). Members exist where S(0) <= Sh; the family runs between the two
roots of S(0)(w) = Sh, and the minimum of S(0)(w) over w is the critical Shields number.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from ..params import AnalyticFamilyOptions, Flow, ReboundLaw, STOKES_DRAG_FACTOR
from ..rebound import restitution, sin_impact_angle
from . import flight
from .stability import classify, jacobian_closed_form, jacobian_finite_difference, jump_map

STATUS_CONVERGED = 0
STATUS_NO_TRANSPORT = 1
STATUS_FAILED = 2
STATUS_FLAGS = {
    STATUS_CONVERGED: "converged",
    STATUS_NO_TRANSPORT: "no_periodic_trajectory_below_threshold",
    STATUS_FAILED: "solver_failed",
}

#: beta = C_D w scanned to bracket the minimum and the roots of S(0)(w); the PT family
#: scales with beta (see module docstring), so one range serves every St.
_BETA_SCAN = np.geomspace(1e-4, 1e4, 801)


def drag_of(St):
    return STOKES_DRAG_FACTOR / St


def trajectory_solution(w, St: float, law: ReboundLaw, small_angle: bool = True) -> dict:
    """The Sh-independent part of the analytical PT with rebound velocity w.

    small_angle=True is Appendix A: xi_x-(0) = -xi_y-(0) / sin(theta) (A10).
    small_angle=False takes the exact angle, xi_x-(0) = -xi_y-(0) / tan(theta): with the
    undisturbed linear profile this is the numerical PT at M -> 0 (its family ends).
    Returns a dict of arrays (broadcast over w) named as in the output contract; members
    for which the rebound laws admit no trajectory are NaN.
    """
    drag = drag_of(St)
    w = np.asarray(w, dtype=float)
    t_f = flight.flight_time(w, drag)
    impact_vy = w - t_f
    e_y = w / (t_f - w)
    sin_theta = sin_impact_angle(law, e_y)
    with np.errstate(invalid="ignore"):
        sin_theta = np.where(sin_theta <= 1.0, sin_theta, np.nan)
        if small_angle:
            impact_vx = -impact_vy / sin_theta
        else:
            impact_vx = -impact_vy * np.sqrt(1.0 - sin_theta**2) / sin_theta
        impact_speed = np.hypot(impact_vx, impact_vy)
        e = restitution(law, sin_theta)
        rebound_speed = e * impact_speed
        rebound_vx = np.sqrt(rebound_speed**2 - w**2)
    decay = np.exp(-drag * t_f)
    shear = (impact_vx - rebound_vx * decay) / flight.shear_response(w, t_f, drag)
    height = flight.jump_height(w, drag)
    return {
        "rebound_vy": w,
        "flight_time": t_f,
        "apex_time": flight.apex_time(w, drag),
        "jump_height": height,
        "jump_length": flight.horizontal_position(t_f, rebound_vx, w, shear, drag),
        "impact_angle": np.degrees(np.arcsin(sin_theta)),
        "rebound_angle": np.degrees(np.arctan2(w, rebound_vx)),
        "e": e,
        "e_y": e_y,
        "impact_vx": impact_vx,
        "impact_vy": impact_vy,
        "impact_speed": impact_speed,
        "rebound_vx": rebound_vx,
        "rebound_speed": rebound_speed,
        "fluid_shear_rate": shear,
        "fluid_velocity_apex": shear * height,
        "fluid_stress_bed": shear / St,
    }


def analytic_solution(w, flow: Flow, law: ReboundLaw) -> dict:
    """The full analytical PT of rebound velocity w in the flow (St, Sh): adds s(0),
    Phi, c(0), Q and M to :func:`trajectory_solution`. M < 0 where S(0) > Sh."""
    sol = trajectory_solution(w, flow.St, law)
    stress = flow.Sh - sol["fluid_stress_bed"]
    phi = stress / (sol["impact_vx"] - sol["rebound_vx"])
    sol.update(
        particle_stress_bed=stress,
        vertical_mass_flux=phi,
        concentration_bed_ascending=phi / sol["rebound_vy"],
        concentration_bed=phi / sol["rebound_vy"] - phi / sol["impact_vy"],
        flux=phi * sol["jump_length"],
        hold_up=phi * sol["flight_time"],
    )
    return sol


def fluid_stress_bed(w, St: float, law: ReboundLaw, small_angle: bool = True):
    """S(0)(w) = U(H) / (St H), NaN where no trajectory exists (A21)."""
    return trajectory_solution(w, St, law, small_angle)["fluid_stress_bed"]


@dataclass
class CriticalShields:
    """Sh_c = min over w of S(0)(w) at one St, and where it is reached."""

    St: float
    critical_shields: float
    rebound_vy: float
    status: int
    message: str


def critical_shields(St: float, law: ReboundLaw, small_angle: bool = True) -> CriticalShields:
    """The transport threshold Sh_c(St) = min_w S(0)(w) (figure 13).

    A coarse scan in beta = C_D w brackets the minimum, a bounded Brent search in ln w
    refines it. small_angle=False: the threshold of the numerical PT model.
    """
    drag = drag_of(St)
    w_scan = _BETA_SCAN / drag
    stress = fluid_stress_bed(w_scan, St, law, small_angle)
    if not np.any(np.isfinite(stress)):
        return CriticalShields(St, np.nan, np.nan, STATUS_FAILED,
                               "no rebound velocity admits a trajectory")
    i = int(np.nanargmin(stress))
    if i in (0, len(w_scan) - 1):
        return CriticalShields(St, np.nan, np.nan, STATUS_FAILED,
                               f"S(0)(w) has no interior minimum for beta in "
                               f"[{_BETA_SCAN[0]:g}, {_BETA_SCAN[-1]:g}]")
    res = minimize_scalar(
        lambda lw: fluid_stress_bed(np.exp(lw), St, law, small_angle),
        bounds=(np.log(w_scan[i - 1]), np.log(w_scan[i + 1])),
        method="bounded",
        options={"xatol": 1e-10},
    )
    return CriticalShields(St, float(res.fun), float(np.exp(res.x)), STATUS_CONVERGED,
                           "converged")


@dataclass
class AnalyticFamily:
    """The analytical PT family of one (St, Sh), its fold and its stability.

    members : arrays on the family coordinate rebound_vy (increasing), named as in the
              output contract; jacobian has shape (n, 2, 2), eigenvalues (n, 2) complex.
    scalars : family-wide numbers (ends, fold, threshold, small-M laws).
    status, message : STATUS_* code and a sentence; an empty family below threshold
              has status STATUS_NO_TRANSPORT.
    """

    flow: Flow
    law: ReboundLaw
    status: int
    message: str
    members: dict = field(default_factory=dict)
    scalars: dict = field(default_factory=dict)


def small_hold_up_beta(flow: Flow, law: ReboundLaw) -> float:
    """beta = C_D xi_y+(0) at M -> 0 on the high-w branch, (C5): a_y St sqrt(Sh/18) - b_y."""
    return float(law.a_y * flow.St * np.sqrt(flow.Sh / 18.0) - law.b_y)


def small_hold_up_flux_ratio(flow: Flow, law: ReboundLaw) -> tuple[float, float]:
    """Q/M in the limit M -> 0 on the high-w branch: (C7) and its large-beta form (C8).

    (C7): Q/M ~ St^3 Sh / 648 (beta - 1), beta = a_y St sqrt(Sh/18) - b_y (C5)
    (C8): Q/M ~ a_y / (648 sqrt 18) St^4 Sh^(3/2)
    """
    St, Sh = flow.St, flow.Sh
    c7 = St**3 * Sh / 648.0 * (small_hold_up_beta(flow, law) - 1.0)
    c8 = law.a_y / (648.0 * np.sqrt(18.0)) * St**4 * Sh**1.5
    return float(c7), float(c8)


def _member_grid(w_lo: float, w_hi: float, w_fold: float, options: AnalyticFamilyOptions):
    n = options.members - 1
    if options.spacing == "cosine":
        unit = 0.5 * (1.0 - np.cos(np.pi * np.arange(n) / (n - 1)))
    else:
        unit = np.linspace(0.0, 1.0, n)
    grid = w_lo + (w_hi - w_lo) * unit
    grid[0], grid[-1] = w_lo, w_hi
    return np.sort(np.append(grid, w_fold))


def analytic_family(flow: Flow, law: ReboundLaw,
                    options: AnalyticFamilyOptions = AnalyticFamilyOptions()) -> AnalyticFamily:
    """Trace the analytical PT family of (St, Sh) between its two M = 0 ends.

    Steps: (1) Sh_c(St) and the w where S(0) is smallest; below threshold, return an empty
    family with status STATUS_NO_TRANSPORT. (2) The ends: roots of S(0)(w) = Sh on either
    side, by Brent's method. (3) The fold: the maximum of M(w) between the ends. (4) The
    members on a grid that includes both ends and the fold, each with its solution and the
    linear stability of its jump map at fixed M (Appendix B), from the closed-form Jacobian
    and, as a check, from central finite differences of the map.
    """
    threshold = critical_shields(flow.St, law)
    scalars = {"critical_shields": threshold.critical_shields,
               "critical_rebound_vy": threshold.rebound_vy}
    c7, c8 = small_hold_up_flux_ratio(flow, law)
    scalars.update(flux_per_hold_up_c7=c7, flux_per_hold_up_c8=c8)
    if threshold.status != STATUS_CONVERGED:
        return AnalyticFamily(flow, law, STATUS_FAILED,
                              f"critical Shields number not found: {threshold.message}",
                              scalars=scalars)
    if flow.Sh <= threshold.critical_shields:
        return AnalyticFamily(
            flow, law, STATUS_NO_TRANSPORT,
            f"Sh = {flow.Sh:g} is not above the transport threshold Sh_c(St = {flow.St:g}) = "
            f"{threshold.critical_shields:.6g}: no periodic trajectory exists",
            scalars=scalars)

    ends = family_ends(flow, law, threshold.rebound_vy)
    if ends is None:
        return AnalyticFamily(flow, law, STATUS_FAILED,
                              "S(0)(w) does not rise above Sh on both sides of its minimum "
                              f"within beta in [{_BETA_SCAN[0]:g}, {_BETA_SCAN[-1]:g}]",
                              scalars=scalars)
    w_lo, w_hi = ends

    def minus_hold_up(w):
        return -float(analytic_solution(w, flow, law)["hold_up"])

    fold = minimize_scalar(minus_hold_up, bounds=(w_lo, w_hi), method="bounded",
                           options={"xatol": 1e-12 * w_hi})
    w_fold = float(fold.x)

    w = _member_grid(w_lo, w_hi, w_fold, options)
    members = analytic_solution(w, flow, law)
    clamp_end_members(members, flow.Sh)
    state = np.stack([members["rebound_vx"], members["rebound_vy"]], axis=-1)
    hold_up = members["hold_up"]
    jac = jacobian_closed_form(members["rebound_vx"], w, hold_up, flow, law)
    jac_fd = jacobian_finite_difference(
        lambda z: jump_map(z, hold_up, flow, law), state, options.jacobian_fd_step)
    eig, max_abs, stable = classify(jac)
    members.update(
        jacobian=jac,
        jacobian_fd_discrepancy=np.max(np.abs(jac - jac_fd), axis=(-2, -1))
        / np.max(np.abs(jac), axis=(-2, -1)),
        eigenvalues=eig,
        max_abs_eigenvalue=max_abs,
        stable=stable,
        status=np.full(w.shape, STATUS_CONVERGED, dtype=np.int8),
    )
    i_fold = int(np.flatnonzero(w == w_fold)[0])
    fold_sol = {k: float(v[i_fold]) for k, v in members.items() if v.ndim == 1}
    boundary = _stability_boundary(w, max_abs, flow, law)
    scalars.update(
        rebound_vy_min=w_lo,
        rebound_vy_max=w_hi,
        fold_rebound_vy=w_fold,
        fold_hold_up=fold_sol["hold_up"],
        fold_flux=fold_sol["flux"],
        stability_boundary_rebound_vy=boundary,
        flux_per_hold_up_stable_end=float(members["jump_length"][-1] / members["flight_time"][-1]),
    )
    return AnalyticFamily(flow, law, STATUS_CONVERGED, "converged", members, scalars)


#: the member quantities that vanish with the vertical flux Phi (M = Phi t_f, Q = Phi L)
_WITH_FLUX = ("hold_up", "flux", "vertical_mass_flux", "concentration_bed",
              "concentration_bed_ascending", "particle_stress_bed")


def clamp_end_members(members: dict, Sh: float) -> None:
    """Members whose M rounds below 0 (at the M = 0 ends, where s(0) = Sh - S(0) is a
    difference of equal numbers) get Phi = 0: M, Q, c(0), s(0) = 0 and S(0) = Sh; the
    flag hold_up_clamped marks them (in place)."""
    clamped = np.asarray(members["hold_up"]) < 0.0
    for name in _WITH_FLUX:
        members[name] = np.where(clamped, 0.0, members[name])
    members["fluid_stress_bed"] = np.where(clamped, Sh, members["fluid_stress_bed"])
    members["hold_up_clamped"] = clamped.astype(np.int8)


def family_ends(flow: Flow, law: ReboundLaw, w_c: float, small_angle: bool = True):
    """The two roots of S(0)(w) = Sh (M = 0) on either side of w_c, the minimum of S(0),
    by Brent's method; None if S(0) does not exceed Sh on both sides within the scan."""
    def excess(w):
        return float(fluid_stress_bed(w, flow.St, law, small_angle)) - flow.Sh

    w_scan = _BETA_SCAN / drag_of(flow.St)
    stress = fluid_stress_bed(w_scan, flow.St, law, small_angle)
    low_side = np.flatnonzero((w_scan < w_c) & (stress > flow.Sh))
    high_side = np.flatnonzero((w_scan > w_c) & (stress > flow.Sh))
    if low_side.size == 0 or high_side.size == 0:
        return None
    return (brentq(excess, w_scan[low_side[-1]], w_c, xtol=1e-14 * w_c, rtol=1e-15),
            brentq(excess, w_c, w_scan[high_side[0]], xtol=1e-14 * w_c, rtol=1e-15))


def _stability_boundary(w, max_abs, flow: Flow, law: ReboundLaw) -> float:
    """w where the largest |eigenvalue| crosses 1, refined by Brent's method; NaN if the
    stability does not change along the family (or changes more than once)."""
    crossings = np.flatnonzero(np.diff(np.sign(max_abs - 1.0)) != 0)
    if crossings.size != 1:
        return np.nan
    i = int(crossings[0])

    def margin(wi):
        sol = analytic_solution(wi, flow, law)
        jac = jacobian_closed_form(sol["rebound_vx"], wi, sol["hold_up"], flow, law)
        return float(classify(jac)[1]) - 1.0

    if margin(w[i]) * margin(w[i + 1]) > 0:
        return np.nan
    return float(brentq(margin, w[i], w[i + 1], xtol=1e-14 * w[i + 1], rtol=1e-15))


def trajectory(w: float, St: float, law: ReboundLaw, samples: int = 401) -> dict:
    """x(t), y(t) of the analytical PT with rebound velocity w (figure 12), from (A3) and
    (A19) with the trajectory's own U(H)/H; Sh plays no part."""
    sol = trajectory_solution(w, St, law)
    drag = drag_of(St)
    t = np.linspace(0.0, float(sol["flight_time"]), samples)
    x = flight.horizontal_position(t, sol["rebound_vx"], w, sol["fluid_shear_rate"], drag)
    y = flight.height(t, w, drag)
    return {"time": t, "x": x, "y": y,
            **{k: float(v) for k, v in sol.items()}}


def critical_shields_table(St_values, law: ReboundLaw, curve_St=(), curve_rebound_vy=()) -> dict:
    """Sh_c for each St (figure 13b), computed independently at each St, and the curves
    S(0)(w) for the St of curve_St on the w grid curve_rebound_vy (figure 13a)."""
    St_values = np.asarray(St_values, dtype=float)
    found = [critical_shields(St, law) for St in St_values]
    curve_rebound_vy = np.asarray(curve_rebound_vy, dtype=float)
    curves = np.array([fluid_stress_bed(curve_rebound_vy, St, law) for St in curve_St])
    return {
        "St": St_values,
        "critical_shields": np.array([f.critical_shields for f in found]),
        "critical_rebound_vy": np.array([f.rebound_vy for f in found]),
        "status": np.array([f.status for f in found], dtype=np.int8),
        "curve_St": np.asarray(curve_St, dtype=float),
        "curve_rebound_vy": curve_rebound_vy,
        "curves": curves.reshape(len(curve_St), curve_rebound_vy.size),
    }
