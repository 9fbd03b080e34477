"""Linear stability of periodic trajectories: the jump map and its Jacobian (Appendix B).

The state of jump n is its rebound velocity z_n = (xi_x+(0), xi_y+(0))_n. One jump maps it
to the impact velocity (flight at fixed hold-up M, the fluid responding to the perturbed
trajectory of all particles alike), the rebound laws map that to z_{n+1}:

    z_{n+1} = F(z_n; M),    F = rebound o flight

A fixed point z* = F(z*) is a periodic trajectory; it is linearly stable when every
eigenvalue of J = dF/dz at z* has modulus below 1. In the analytical model (B1)-(B3):

    xi_y-(0) = w - t_f(w)
    xi_x-(0) = G P(t_f) + xi_x+(0) E,     E = exp(-C_D t_f)
    G = U(H)/H = St (Sh - Phi (xi_x-(0) - xi_x+(0))),   Phi = M / t_f

The last two are linear in G and are solved exactly:
G = St (Sh + Phi xi_x+(0) (1 - E)) / (1 + St Phi P). J = A B with A from (B5)-(B8),
B11 and B22 from (B9) and (B11); B12, misprinted in the paper (docs/numerics.md), is derived here by
differentiating xi_x-(0) with respect to w at fixed xi_x+(0) and M.
"""
from __future__ import annotations

import numpy as np

from ..params import Flow, ReboundLaw
from ..rebound import rebound_jacobian_small_angle, rebound_velocity
from . import flight


def flight_to_impact(rebound_vx, rebound_vy, hold_up, flow: Flow):
    """Impact velocity (xi_x-(0), xi_y-(0)) after one jump at fixed hold-up (B2)-(B3)."""
    drag = flow.drag
    w = np.asarray(rebound_vy, dtype=float)
    t_f = flight.flight_time(w, drag)
    decay = np.exp(-drag * t_f)
    response = flight.shear_response(w, t_f, drag)
    phi = np.asarray(hold_up) / t_f
    shear = flow.St * (flow.Sh + phi * rebound_vx * (1.0 - decay)) / (1.0 + flow.St * phi * response)
    return shear * response + rebound_vx * decay, w - t_f


def jump_map(state, hold_up, flow: Flow, law: ReboundLaw):
    """F(z; M): rebound velocity of the next jump, state z = (..., 2) = (xi_x+, xi_y+)."""
    state = np.asarray(state, dtype=float)
    impact_vx, impact_vy = flight_to_impact(state[..., 0], state[..., 1], hold_up, flow)
    return np.stack(rebound_velocity(law, impact_vx, impact_vy, small_angle=True), axis=-1)


def flight_jacobian(rebound_vx, rebound_vy, hold_up, flow: Flow):
    """B = d(xi_x-, xi_y-) / d(xi_x+, xi_y+) at fixed M, shape (..., 2, 2)."""
    drag, St = flow.drag, flow.St
    u0 = np.asarray(rebound_vx, dtype=float)
    w = np.asarray(rebound_vy, dtype=float)
    hold_up = np.asarray(hold_up, dtype=float)
    t_f = flight.flight_time(w, drag)
    dt_f = flight.flight_time_derivative(w, drag)
    decay = np.exp(-drag * t_f)
    ddecay = -drag * dt_f * decay
    response = flight.shear_response(w, t_f, drag)
    dresponse = flight.shear_response_derivative(w, drag)
    phi = hold_up / t_f
    dphi = -phi * dt_f / t_f
    numer = St * (flow.Sh + phi * u0 * (1.0 - decay))
    denom = 1.0 + St * phi * response
    shear = numer / denom
    b11 = (decay + St * phi * response) / denom                        # (B9)
    dnumer = St * u0 * (dphi * (1.0 - decay) - phi * ddecay)
    ddenom = St * (dphi * response + phi * dresponse)
    dshear = (dnumer * denom - numer * ddenom) / denom**2
    b12 = dshear * response + shear * dresponse + u0 * ddecay           # derived afresh
    b22 = 1.0 - dt_f                                                    # (B11)
    zero = np.zeros_like(b11)
    return np.stack([np.stack([b11, b12], -1), np.stack([zero, b22], -1)], -2)


def jacobian_closed_form(rebound_vx, rebound_vy, hold_up, flow: Flow, law: ReboundLaw):
    """J = A B, the closed-form Jacobian of the analytical jump map, shape (..., 2, 2)."""
    impact_vx, impact_vy = flight_to_impact(rebound_vx, rebound_vy, hold_up, flow)
    return rebound_jacobian_small_angle(law, impact_vx, impact_vy) @ flight_jacobian(
        rebound_vx, rebound_vy, hold_up, flow)


def jacobian_finite_difference(fun, state, rel_step: float = 1e-6):
    """Central-difference Jacobian of a vectorised map fun: (..., n) -> (..., n).

    The step of component j is rel_step * max(|z_j|, 1); the truncation error is
    O(step^2), the round-off O(eps / step).
    """
    state = np.asarray(state, dtype=float)
    n = state.shape[-1]
    columns = []
    for j in range(n):
        step = rel_step * np.maximum(np.abs(state[..., j]), 1.0)
        offset = np.zeros_like(state)
        offset[..., j] = step
        columns.append((fun(state + offset) - fun(state - offset)) / (2.0 * step[..., None]))
    return np.stack(columns, axis=-1)


def classify(jacobian):
    """Eigenvalues (..., 2) complex, their largest modulus, and the stable flag (1 or 0)."""
    eig = np.linalg.eigvals(jacobian)
    max_abs = np.max(np.abs(eig), axis=-1)
    return eig, max_abs, (max_abs < 1.0).astype(np.int8)


def boundary_values(rebound_vy, values: dict, boundary_rebound_vy: float) -> dict:
    """Each member quantity of a family (values: name -> array over the members, in the
    order of rebound_vy, increasing) linearly interpolated in w at the w where the stability
    label changes; NaN where that w is not within the family."""
    w = np.asarray(rebound_vy, float)
    inside = np.isfinite(boundary_rebound_vy) and w.size > 1 and w[0] <= boundary_rebound_vy <= w[-1]
    return {name: float(np.interp(boundary_rebound_vy, w, np.asarray(v, float))) if inside
            else np.nan for name, v in values.items()}


def stable_branch_value(member_hold_up, member_values, stable, hold_up, log_hold_up: bool = True,
                        fold_hold_up: float = np.inf):
    """A quantity of the stable branch of a family at the given hold-up(s): interpolated
    linearly in log M (log_hold_up) or in M between the stable members (member_hold_up,
    member_values, stable: arrays over the members); NaN outside the stable members' range
    of M, beyond fold_hold_up, or where no member is stable. Returns a float for a scalar
    hold_up, else an array of its shape."""
    hold_up = np.asarray(hold_up, float)
    out = np.full(hold_up.shape, np.nan)
    m = np.asarray(member_hold_up, float)
    v = np.asarray(member_values, float)
    keep = np.asarray(stable, bool) & np.isfinite(m) & np.isfinite(v) & (m > 0)
    if np.count_nonzero(keep) > (0 if log_hold_up else 1):
        order = np.argsort(m[keep])
        m, v = m[keep][order], v[keep][order]
        inside = (np.isfinite(hold_up) & (hold_up >= m[0]) & (hold_up <= m[-1])
                  & (hold_up <= fold_hold_up))
        x, at = (np.log(m), np.log(hold_up[inside])) if log_hold_up else (m, hold_up[inside])
        out[inside] = np.interp(at, x, v)
    return out if out.ndim else float(out)


def dilute_end_value(member_hold_up, member_values, stable, hold_up):
    """A quantity of the stable branch below its least member of M > 0, near its dilute end
    (M = 0 on the high-w branch: the fluid undisturbed, every quantity smooth in M there):
    interpolated linearly in M between the end and its neighbour of M > 0. The members
    (arrays) come ordered along the family with that end last; NaN where the end is not a
    stable member of M = 0, where a member between is unstable, or above the neighbour's M
    (stable_branch_value covers the members' range). A quantity that vanishes with M (the
    flux) is passed per unit M (Q/M; L/t_f at the end), so that the line is its slope's.
    Returns a float for a scalar hold_up, else an array of its shape."""
    hold_up = np.asarray(hold_up, float)
    out = np.full(hold_up.shape, np.nan)
    m = np.asarray(member_hold_up, float)
    v = np.asarray(member_values, float)
    stable = np.asarray(stable, bool)
    if m.size < 2 or m[-1] != 0 or not stable[-1] or not np.isfinite(v[-1]):
        return out if out.ndim else float(out)
    inner = np.flatnonzero(np.isfinite(m[:-1]) & (m[:-1] > 0) & np.isfinite(v[:-1]))
    if inner.size and stable[inner[-1]:].all():
        j = inner[-1]
        inside = np.isfinite(hold_up) & (hold_up >= 0) & (hold_up < m[j])
        out[inside] = np.interp(hold_up[inside], [0.0, m[j]], [v[-1], v[j]])
    return out if out.ndim else float(out)


def above_unstable_branch(member_hold_up, member_flux, stable, hold_up, flux) -> bool:
    """Whether every (hold_up, flux) point (arrays) lies above the family's unstable branch
    (its flux linearly interpolated in M between the unstable members) wherever that branch
    reaches its hold-up; True where there is no unstable member."""
    unstable = ~np.asarray(stable, bool)
    if not unstable.any():
        return True
    m, q = np.asarray(member_hold_up, float)[unstable], np.asarray(member_flux, float)[unstable]
    order = np.argsort(m)
    m, q = m[order], q[order]
    hold_up, flux = np.asarray(hold_up, float), np.asarray(flux, float)
    inside = (hold_up >= m[0]) & (hold_up <= m[-1])
    return bool(np.all(flux[inside] > np.interp(hold_up[inside], m, q)))
