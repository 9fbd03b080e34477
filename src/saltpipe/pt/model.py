"""The numerical PT's model of one member (paper §2.1, eqs 2.1-2.11; docs/numerics.md): the
exact vertical motion in apex coordinates, the right-hand sides of the horizontal motion and
the fluid with their Jacobians, and the member's solution type. saltpipe.pt.numeric has the
method's overview.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..params import Flow, ReboundLaw
from ..rebound import restitution, sin_impact_angle
from . import flight
from .analytic import STATUS_CONVERGED
from .analytic import STATUS_FLAGS as ANALYTIC_STATUS_FLAGS

STATUS_UNPHYSICAL = 3
STATUS_NEGATIVE_FLUX = 4
STATUS_FLAGS = {**ANALYTIC_STATUS_FLAGS, STATUS_UNPHYSICAL: "bed_concentration_above_cap",
                STATUS_NEGATIVE_FLUX: "negative_vertical_flux"}


def boundary_velocities(w, drag, law: ReboundLaw) -> dict:
    """Exact-angle boundary velocities of the trajectory with rebound velocity w:
    u0 = xi_x+(0), u1 = xi_x-(0), and the impact quantities (NaN where none exists)."""
    w = np.asarray(w, dtype=float)
    t_f = flight.flight_time(w, drag)
    impact_vy = w - t_f
    sin_theta = sin_impact_angle(law, w / (t_f - w))
    with np.errstate(invalid="ignore"):
        sin_theta = np.where(sin_theta <= 1.0, sin_theta, np.nan)
        impact_speed = -impact_vy / sin_theta
        impact_vx = impact_speed * np.sqrt(1.0 - sin_theta**2)
        rebound_speed = restitution(law, sin_theta) * impact_speed
        rebound_vx = np.sqrt(rebound_speed**2 - w**2)
    return {"flight_time": t_f, "impact_vy": impact_vy, "impact_vx": impact_vx,
            "impact_speed": impact_speed, "rebound_vx": rebound_vx,
            "rebound_speed": rebound_speed, "sin_theta": sin_theta}


def _phi_scaled(sigma, z):
    """phi(sigma z) / sigma^2, phi(x) = x - ln(1 + x); a series where sigma z is small."""
    x = sigma * z
    with np.errstate(divide="ignore", invalid="ignore"):
        direct = (x - np.log1p(x)) / sigma**2
    series = z * z * (0.5 + x * (-1 / 3 + x * (0.25 + x * (-0.2 + x * (1 / 6 - x / 7)))))
    return np.where(np.abs(x) < 1e-2, series, direct)


def apex_coordinates(sigma, beta, rtol: float = 1e-15):
    """z+ > 0 and z- < 0 with phi(sigma z) = phi(beta) sigma^2, so that the vertical
    velocity at height H (1 - sigma^2) is xi_y+- = sigma z+- / C_D (safeguarded Newton,
    until no step exceeds rtol |z|, or 100 iterations)."""
    sigma = np.asarray(sigma, dtype=float)
    if sigma.size == 1:   # (the shooting's right-hand side: numpy's overhead was 97 %)
        z = [np.full(sigma.shape, _apex_coordinate(float(sigma.flat[0]), beta, sign, rtol))
             for sign in (1.0, -1.0)]
        return z[0], z[1]
    target = beta - np.log1p(beta)
    out = []
    for sign in (1.0, -1.0):
        with np.errstate(divide="ignore"):
            lo = np.where(sign > 0, 0.0, -1.0 / np.maximum(sigma, 1e-300))
            hi = np.where(sign > 0, beta / np.maximum(sigma, 1e-300) * (1 + 1e-12), 0.0)
        lo = np.maximum(lo, -1e300)
        hi = np.minimum(hi, 1e300)
        z = np.full(sigma.shape, sign * np.sqrt(2.0 * target))
        z = np.clip(z, lo, hi)
        for _ in range(100):
            g = _phi_scaled(sigma, z) - target
            # phi is decreasing in z for z < 0 and increasing for z > 0
            if sign > 0:
                hi = np.where(g > 0, z, hi)
                lo = np.where(g <= 0, z, lo)
            else:
                lo = np.where(g > 0, z, lo)
                hi = np.where(g <= 0, z, hi)
            with np.errstate(divide="ignore", invalid="ignore"):
                slope = z / (1.0 + sigma * z)
                step = g / slope
            new = z - step
            bad = ~np.isfinite(new) | (new < lo) | (new > hi)
            new = np.where(bad, 0.5 * (lo + hi), new)
            if np.all(np.abs(new - z) <= rtol * np.abs(z) + 1e-300):
                z = new
                break
            z = new
        out.append(z)
    return out[0], out[1]


def _ieee_div(a: float, b: float) -> float:
    """a / b as numpy divides (inf or nan for b = 0), for _apex_coordinate."""
    if b != 0.0:
        return a / b
    return math.nan if a == 0.0 or math.isnan(a) else math.copysign(math.inf, a) * math.copysign(1.0, b)


def _apex_coordinate(sigma: float, beta: float, sign: float, rtol: float) -> float:
    """apex_coordinates for one sigma and one branch (sign), in floats: the same
    safeguarded Newton on the same function, step for step."""
    target = beta - math.log1p(beta)
    if sign > 0:
        lo, hi = 0.0, min(beta / max(sigma, 1e-300) * (1 + 1e-12), 1e300)
    else:
        lo, hi = max(-1.0 / max(sigma, 1e-300), -1e300), 0.0
    z = min(max(sign * math.sqrt(2.0 * target), lo), hi)
    for _ in range(100):
        x = sigma * z
        if abs(x) < 1e-2:
            scaled = z * z * (0.5 + x * (-1 / 3 + x * (0.25 + x * (-0.2 + x * (1 / 6 - x / 7)))))
        elif x > -1.0:
            scaled = _ieee_div(x - math.log1p(x), sigma**2)
        else:
            scaled = math.inf if x == -1.0 else math.nan
        g = scaled - target
        if g > 0:
            hi, lo = (z, lo) if sign > 0 else (hi, z)
        elif g <= 0:
            hi, lo = (hi, z) if sign > 0 else (z, lo)
        new = z - _ieee_div(g, _ieee_div(z, 1.0 + x))
        if not math.isfinite(new) or new < lo or new > hi:
            new = 0.5 * (lo + hi)
        if abs(new - z) <= rtol * abs(z) + 1e-300:
            return new
        z = new
    return z


@dataclass
class Geometry:
    """The exact vertical motion of one member, as needed by the right-hand sides."""

    w: float
    drag: float
    beta: float
    height: float
    flight_time: float
    rebound_vx: float
    impact_vx: float
    boundary: dict

    apex_spline: object = None

    @classmethod
    def of(cls, w: float, flow: Flow, law: ReboundLaw) -> "Geometry":
        drag = flow.drag
        b = boundary_velocities(w, drag, law)
        return cls(w=w, drag=drag, beta=drag * w, height=float(flight.jump_height(w, drag)),
                   flight_time=float(b["flight_time"]), rebound_vx=float(b["rebound_vx"]),
                   impact_vx=float(b["impact_vx"]), boundary=b)

    def apex(self, sigma, exact: bool = False):
        """(z+, z-) at sigma: by default from a cubic spline through 2001 exact values
        (relative error ~1e-13), which makes the collocation's many evaluations cheap;
        exact=True solves for them (the shooting method does, to stay independent)."""
        if exact:
            return apex_coordinates(sigma, self.beta)
        if self.apex_spline is None:
            from scipy.interpolate import CubicSpline

            grid = np.linspace(0.0, 1.0, 2001)
            # 1e-14 is far below the spline's own error and saves most of the iterations
            self.apex_spline = CubicSpline(grid, np.vstack(apex_coordinates(grid, self.beta, 1e-14)),
                                           axis=1)
        zp, zm = self.apex_spline(sigma)
        return zp, zm


def _capped(c, cap):
    return cap * np.tanh(c / cap)


def rhs(sigma, state, phi, geo: Geometry, flow: Flow, cap: float, exact: bool = False):
    """d/d sigma of (xi_x+, xi_x-, U, x+, x-) at sigma (m,), state (5, m)."""
    zp, zm = geo.apex(sigma, exact)
    xp, xm, fluid = state[0], state[1], state[2]
    scale = -2.0 * geo.height * geo.drag
    with np.errstate(divide="ignore", invalid="ignore"):
        conc = phi * geo.drag * (1.0 / zp - 1.0 / zm) / sigma
    conc = np.where(sigma > 0, conc, np.inf)
    stress = flow.Sh - phi * (xm - xp)
    return np.vstack([
        scale * geo.drag * (fluid - xp) / zp,
        scale * geo.drag * (fluid - xm) / zm,
        -2.0 * geo.height * sigma * flow.St * stress / (1.0 - _capped(conc, cap)),
        scale * xp / zp,
        scale * xm / zm,
    ])


def rhs_jacobian(sigma, state, phi, geo: Geometry, flow: Flow, cap: float):
    """d rhs / d state (5, 5, m) and d rhs / d Phi (5, 1, m), in closed form."""
    zp, zm = geo.apex(sigma)
    xp, xm = state[0], state[1]
    m = sigma.size
    a = -2.0 * geo.height * geo.drag**2
    a_x = -2.0 * geo.height * geo.drag
    b = -2.0 * geo.height * flow.St * sigma
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = geo.drag * (1.0 / zp - 1.0 / zm) / sigma
        conc = np.where(sigma > 0, phi * kappa, np.inf)
        capped = _capped(conc, cap)
        slope = np.where(sigma > 0, 1.0 - np.tanh(conc / cap) ** 2, 0.0)
        dcap_dphi = np.where(sigma > 0, slope * kappa, 0.0)
    inv = 1.0 / (1.0 - capped)
    stress = flow.Sh - phi * (xm - xp)
    jac = np.zeros((5, 5, m))
    jac[0, 0], jac[0, 2] = -a / zp, a / zp
    jac[1, 1], jac[1, 2] = -a / zm, a / zm
    jac[2, 0], jac[2, 1] = b * phi * inv, -b * phi * inv
    jac[3, 0] = a_x / zp
    jac[4, 1] = a_x / zm
    dphi = np.zeros((5, 1, m))
    dphi[2, 0] = b * (-(xm - xp) * inv + stress * dcap_dphi * inv**2)
    return jac, dphi


def rhs_rebound_vy_derivative(sigma, state, phi, geo: Geometry, flow: Flow, cap: float):
    """d rhs / d w (5, m) at fixed state, sigma and hold-up M = Phi t_f(w), in closed form:
    w moves H (dH/dw = w / (1 + beta)), z+- (dz/d beta = beta (1 + sigma z) / ((1 + beta) z),
    from differentiating phi(sigma z) = phi(beta) sigma^2) and Phi = M / t_f(w)."""
    zp, zm = geo.apex(sigma)
    xp, xm, fluid = state[0], state[1], state[2]
    beta, drag, height = geo.beta, geo.drag, geo.height
    dheight = geo.w / (1.0 + beta) / height                      # (dH/dw) / H
    dzp = drag * beta * (1.0 + sigma * zp) / ((1.0 + beta) * zp)
    dzm = drag * beta * (1.0 + sigma * zm) / ((1.0 + beta) * zm)
    dphi = -phi * float(flight.flight_time_derivative(geo.w, drag)) / geo.flight_time
    scale = -2.0 * height * drag
    inner = sigma > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = drag * (1.0 / zp - 1.0 / zm) / sigma
        dkappa = drag * (-dzp / zp**2 + dzm / zm**2) / sigma
        conc = np.where(inner, phi * kappa, np.inf)
        capped = _capped(conc, cap)
        slope = np.where(inner, 1.0 - np.tanh(conc / cap) ** 2, 0.0)
        dcapped = np.where(inner, slope * (dphi * kappa + phi * dkappa), 0.0)
    stress = flow.Sh - phi * (xm - xp)
    inv = 1.0 / (1.0 - capped)
    f_fluid = -2.0 * height * sigma * flow.St
    return np.vstack([
        scale * drag * (fluid - xp) / zp * (dheight - dzp / zp),
        scale * drag * (fluid - xm) / zm * (dheight - dzm / zm),
        f_fluid * (stress * inv * dheight - dphi * (xm - xp) * inv + stress * dcapped * inv**2),
        scale * xp / zp * (dheight - dzp / zp),
        scale * xm / zm * (dheight - dzm / zm),
    ])


@dataclass
class MemberSolution:
    """One member of the numerical PT family (or a failure with its message)."""

    w: float
    status: int
    message: str
    vertical_flux: float = np.nan
    sigma: np.ndarray = field(default_factory=lambda: np.empty(0))
    state: np.ndarray = field(default_factory=lambda: np.empty((5, 0)))
    geometry: Geometry | None = None
    wall_time: float = 0.0
    nodes: int = 0
    #: Phi rounded below 0 (an M = 0 end member) and was set to 0 (numeric_family)
    clamped: bool = False
    #: the solve_bvp tolerance it converged at (NaN: by shooting, or not converged)
    tolerance: float = np.nan

    @property
    def converged(self) -> bool:
        return self.status == STATUS_CONVERGED
