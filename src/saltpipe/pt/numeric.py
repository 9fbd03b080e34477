"""Numerical solution of the PT model (paper §2.1, eqs 2.1-2.11; docs/numerics.md).

(Over 500 lines: one solver, assembled from small tested stages — geometry, right-hand
side and Jacobian, collocation, shooting, family continuation through the fold, its
stability and studies — that share the Geometry and MemberSolution types.)

For a vertical rebound velocity w = xi_y+(0) the vertical motion is exact (flight.py), and
with the exact impact angle the rebound laws fix both boundary velocities:
u0 = xi_x+(0) and u1 = xi_x-(0) (boundary_velocities). What remains is the horizontal
motion of the two branches coupled to the fluid, with the vertical flux Phi = c+ xi_y+ =
-c- xi_y- (2.9) as unknown:

    xi_y+- d xi_x+- / dy = C_D (U - xi_x+-)                    (2.1)
    (1 - c) dU/dy = St S,   S = Sh - s,   s = Phi (xi_x- - xi_x+)   (2.4, 2.7-2.9)
    c = Phi (1/xi_y+ - 1/xi_y-)

with xi_x+(0) = u0, xi_x-(0) = u1, U(0) = 0 and xi_x+(H) = xi_x-(H). Then M = Phi t_f,
Q = Phi L exactly.

Apex singularity: xi_y+- ~ +-sqrt(2 (H - y)). With y = H (1 - sigma^2) (sigma = 0 at the
apex, 1 at the bed) and xi_y+- = sigma z+-(sigma) / C_D, z+- smooth and non-zero, every
right-hand side is finite: d xi_x+-/d sigma = -2 H C_D^2 (U - xi_x+-) / z+-. z+- solves
phi(sigma z) = phi(beta) sigma^2 with phi(x) = x - ln(1 + x), the exact vertical motion
written as height below the apex.

The pole of 1/(1 - c): c ~ 1/sigma diverges at the apex (integrably in y), so 1 - c < 0 in
a layer of thickness ~ Phi below it. Only inside the factor 1/(1 - c) of (2.4), c is
replaced by the smooth cap c_max tanh(c / c_max) (`concentration_cap`); dm/dy = c is
untouched, so M = Phi t_f stays exact. The sensitivity of M and Q to c_max is reported.

Two independent methods: collocation (scipy.integrate.solve_bvp) on the sigma formulation,
and shooting from the apex (unknowns xi_x(H), U(H), Phi) with an adaptive 8th-order
integrator and Newton's method. The stability map re-solves the fluid for a perturbed
trajectory at fixed M (all particles perturbed alike).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.integrate import solve_bvp, solve_ivp
from scipy.optimize import minimize_scalar

from ..params import Flow, NumericOptions, ReboundLaw  # noqa: F401 (NumericOptions: part of this API)
from ..rebound import restitution, rebound_velocity, sin_impact_angle
from . import collocation, flight
from .analytic import STATUS_CONVERGED, STATUS_FAILED, STATUS_NO_TRANSPORT
from .analytic import STATUS_FLAGS as ANALYTIC_STATUS_FLAGS
from .analytic import critical_shields, family_ends, trajectory_solution
from .stability import classify, jacobian_finite_difference

STATUS_UNPHYSICAL = 3
STATUS_NEGATIVE_FLUX = 4
STATUS_FLAGS = {**ANALYTIC_STATUS_FLAGS, STATUS_UNPHYSICAL: "bed_concentration_above_cap",
                STATUS_NEGATIVE_FLUX: "negative_vertical_flux"}

#: solve_bvp's mesh refinement is given up once the nodes it adds have grown by this ratio
#: or more this many iterations running, to at least this many: a refinement that piles
#: nodes onto one point (near the apex of a member next to an M = 0 end, at the strict
#: tolerance) and whose residual grows as it does, which would only stop at max_nodes
DIVERGING_RATIO, DIVERGING_RUNS, DIVERGING_NODES = 1.8, 3, 64


class MeshDiverges(Exception):
    """solve_bvp's mesh refinement diverges (see _watched): the solve is given up."""


def _watched(fun_jac):
    """fun_jac, raising MeshDiverges as soon as solve_bvp's meshes (one per iteration, seen
    in its Jacobian calls) show a diverging refinement."""
    sizes = []

    def watched(x, *args):
        if not sizes or x.size > sizes[-1]:
            sizes.append(x.size)
            added = np.diff(sizes)
            runs = DIVERGING_RUNS
            if (added.size > runs and added[-1] >= DIVERGING_NODES
                    and np.all(added[-runs:] >= DIVERGING_RATIO * added[-runs - 1:-1])):
                raise MeshDiverges(f"the mesh refinement diverges (nodes added "
                                   f"{', '.join(str(a) for a in added[-runs - 1:])}; "
                                   f"{sizes[-1]} nodes)")
        return fun_jac(x, *args)
    return watched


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


def _analytic_flux(geo: Geometry, flow: Flow, law: ReboundLaw):
    """Shear U(H)/H and flux Phi >= 0 of the analytical (linear U, exact angle) member."""
    sol = trajectory_solution(geo.w, flow.St, law, small_angle=False)
    shear = float(sol["fluid_shear_rate"])
    return shear, max(float((flow.Sh - shear / flow.St) / (geo.impact_vx - geo.rebound_vx)), 0.0)


def _analytic_guess(geo: Geometry, shear: float, sigma):
    """Initial guess: the analytical trajectory in U = shear * y, sampled on sigma."""
    y = geo.height * (1.0 - sigma**2)
    # times on each branch from the closed-form heights
    t_m = float(flight.apex_time(geo.w, geo.drag))
    t = np.linspace(0.0, geo.flight_time, 4001)
    heights = flight.height(t, geo.w, geo.drag)
    up = t <= t_m
    t_up = np.interp(y, heights[up], t[up])
    t_down = np.interp(y, heights[~up][::-1], t[~up][::-1])
    vx = lambda tt: flight.horizontal_velocity(tt, geo.rebound_vx, geo.w, shear, geo.drag)  # noqa: E731
    px = lambda tt: flight.horizontal_position(tt, geo.rebound_vx, geo.w, shear, geo.drag)  # noqa: E731
    return np.vstack([vx(t_up), vx(t_down), shear * y, px(t_up), px(t_down)])


def initial_mesh(geo: Geometry, phi: float, options: NumericOptions) -> np.ndarray:
    """Uniform nodes plus a geometric cluster at the apex that reaches below the layer,
    sigma ~ kappa / c_max with c ~ kappa / sigma, where 1/(1 - c) changes: the layer thins
    as Phi -> 0 and collocation refinement alone would not find it in time."""
    zp, zm = geo.apex(np.array([0.0]))
    kappa = max(phi, 1e-14) * geo.drag * (1.0 / zp[0] - 1.0 / zm[0])
    finest = min(max(0.05 * kappa / options.concentration_cap, 1e-12), 1e-2)
    cluster = np.geomspace(finest, 0.1, 40)
    return np.unique(np.concatenate([[0.0], cluster, np.linspace(0.0, 1.0, options.initial_nodes)]))


#: the collocation's components: xi_x+, xi_x-, U (the state's rows 3, 4 are x+, x-)
VELOCITIES = 3


def with_positions(rho, velocities, phi, geo: Geometry, flow: Flow, cap: float) -> np.ndarray:
    """The state (5, m) of a collocation solution of the velocities (3, m) on the mesh rho:
    x+- by the scheme's own quadrature (Simpson's rule with the Hermite midpoint state:
    what the collocation of x+- would give, without differencing them), with x+(0) = 0 at
    the bed and x+ = x- at the apex (rho = 0)."""
    f = 2.0 * rho * rhs(rho * rho, velocities, phi, geo, flow, cap)
    r_mid, y_mid = collocation.midpoints(rho, velocities, f[:VELOCITIES])
    f_mid = 2.0 * r_mid * rhs(r_mid * r_mid, y_mid, phi, geo, flow, cap)
    h = np.diff(rho)
    steps = h / 6.0 * (f[VELOCITIES:, :-1] + 4.0 * f_mid[VELOCITIES:] + f[VELOCITIES:, 1:])
    positions = np.concatenate([np.zeros((2, 1)), np.cumsum(steps, axis=1)], axis=1)
    return np.vstack([velocities, positions - positions[0, -1]])


def solve_member(w: float, flow: Flow, law: ReboundLaw, options: NumericOptions,
                 guess: MemberSolution | None = None, cap: float | None = None,
                 guess_tolerance: bool = False) -> MemberSolution:
    """The numerical PT with rebound velocity w, by collocation (solve_bvp).

    guess: a neighbouring member to start from (else the analytical solution).
    guess_tolerance: start at the tolerance the guess converged at (skip the strict one
    if it needed the relaxed one: a search that re-solves near one member). Never raises
    for a solver failure: the member comes back with status and message.
    """
    start = time.perf_counter()
    cap = options.concentration_cap if cap is None else cap
    geo = Geometry.of(w, flow, law)
    if not (np.isfinite(geo.rebound_vx) and np.isfinite(geo.impact_vx)):
        return MemberSolution(w, STATUS_FAILED, "the rebound laws admit no trajectory at this w")
    def starts():
        """(Phi, mesh, state): the neighbour's solution, then (if needed) the analytical one."""
        if guess is not None and guess.converged:
            sigma = initial_mesh(geo, guess.vertical_flux, options)
            order = np.argsort(guess.sigma)
            state = np.array([np.interp(sigma, guess.sigma[order], row[order]) for row in guess.state])
            # shift the guess's boundary values to this member's
            state[0] += (geo.rebound_vx - state[0, -1]) * sigma**2
            state[1] += (geo.impact_vx - state[1, -1]) * sigma**2
            yield guess.vertical_flux, sigma, state
        shear, phi_analytic = _analytic_flux(geo, flow, law)
        sigma = initial_mesh(geo, phi_analytic, options)
        yield phi_analytic, sigma, _analytic_guess(geo, shear, sigma)

    # collocation in rho = sqrt(sigma) (the apex layer, sigma ~ kappa, is sqrt(kappa) wide)
    # of the velocities (xi_x+, xi_x-, U) only: the positions x+- are quadratures of them,
    # added afterwards (with_positions). As collocation components their derivative's
    # round-off, eps |x| / h, made the residual grow as the refinement put intervals of
    # 1e-8 below the apex, so that the strict tolerance failed near an M = 0 end
    def fun(rho, y, p):
        return 2.0 * rho * rhs(rho * rho, y, p[0], geo, flow, cap)[:VELOCITIES]

    def fun_jac(rho, y, p):
        jac, dphi = rhs_jacobian(rho * rho, y, p[0], geo, flow, cap)
        return 2.0 * rho * jac[:VELOCITIES, :VELOCITIES], 2.0 * rho * dphi[:VELOCITIES]

    def bc(ya, yb, p):
        return np.array([ya[0] - ya[1], yb[0] - geo.rebound_vx, yb[1] - geo.impact_vx, yb[2]])

    bc_a, bc_b = np.zeros((4, 3)), np.zeros((4, 3))
    bc_a[0, 0], bc_a[0, 1] = 1.0, -1.0
    bc_b[1, 0] = bc_b[2, 1] = bc_b[3, 2] = 1.0

    def bc_jac(ya, yb, p):
        return bc_a, bc_b, np.zeros((4, 1))

    # near the M = 0 ends the apex layer gets too thin to resolve at the requested
    # tolerance: relax it (Phi to ~1e-6 on the main case's stable branch, the convergence
    # study; far less next to an end: docs/numerics.md); where
    # the neighbour's solution leads nowhere (next to an end that needed shooting), start
    # afresh from the analytical one (at St = 400, Sh = 120 Sh_c: 0.1 s, where shooting took
    # 2-27 s and could fail); last, fall back on shooting, which resolves the layer adaptively
    tolerances = (options.tolerance, 100.0 * options.tolerance)
    if guess_tolerance and guess is not None and guess.tolerance == tolerances[1]:
        tolerances = tolerances[1:]
    message, first = "", None
    for phi0, sigma, state in starts():
        first = first or (phi0, sigma, state)
        for tol in tolerances:
            try:
                with np.errstate(all="ignore"):
                    res = solve_bvp(fun, bc, np.sqrt(sigma), state[:VELOCITIES], p=[phi0], tol=tol,
                                    max_nodes=options.max_nodes, fun_jac=_watched(fun_jac),
                                    bc_jac=bc_jac)
            except MeshDiverges as err:
                message = f"solve_bvp: {err}"
                continue
            except (ValueError, np.linalg.LinAlgError, FloatingPointError) as err:
                message = f"solve_bvp raised: {err}"
                continue
            if res.success and np.all(np.isfinite(res.y)):
                note = "converged" if tol == options.tolerance else f"converged at tolerance {tol:g}"
                phi = float(res.p[0])
                return MemberSolution(w, STATUS_CONVERGED, note, phi, res.x**2,
                                      with_positions(res.x, res.y, phi, geo, flow, cap), geo,
                                      time.perf_counter() - start, res.x.size, tolerance=tol)
            message = f"solve_bvp: {res.message}"
    phi0, sigma, state = first
    seed = MemberSolution(w, STATUS_CONVERGED, "guess", phi0, sigma, state, geo)
    shot = shoot_member(w, flow, law, options, seed, cap)
    shot.wall_time = time.perf_counter() - start
    if shot.converged:
        shot.message = f"converged by shooting ({message})"
        return shot
    return MemberSolution(w, STATUS_FAILED, f"{message}; {shot.message}", geometry=geo,
                          wall_time=shot.wall_time)


def shoot_member(w: float, flow: Flow, law: ReboundLaw, options: NumericOptions,
                 guess: MemberSolution, cap: float | None = None) -> MemberSolution:
    """The same member by shooting from the apex: unknowns (xi_x(H), U(H), Phi), residuals
    xi_x+(0) - u0, xi_x-(0) - u1, U(0) at the bed; Newton with finite-difference Jacobian
    on a DOP853 integration (rtol = shooting_rtol)."""
    start = time.perf_counter()
    cap = options.concentration_cap if cap is None else cap
    geo = Geometry.of(w, flow, law)

    def integrate(unknowns):
        apex_vx, apex_u, phi = unknowns
        sol = solve_ivp(lambda s, y: rhs(np.atleast_1d(s), y[:, None], phi, geo, flow, cap,
                                         exact=True)[:, 0],
                        (0.0, 1.0), [apex_vx, apex_vx, apex_u, 0.0, 0.0], method="DOP853",
                        rtol=options.shooting_rtol, atol=1e-14 * max(abs(geo.impact_vx), 1.0),
                        dense_output=True)
        return sol

    def residual(unknowns):
        end = integrate(unknowns).y[:, -1]
        return np.array([end[0] - geo.rebound_vx, end[1] - geo.impact_vx, end[2]])

    x = np.array([guess.state[0, 0], guess.state[2, 0], guess.vertical_flux])
    scale = np.array([abs(geo.impact_vx), abs(geo.impact_vx), max(guess.vertical_flux, 1e-8)])
    # Newton to the accuracy the integrator allows, with differences above its noise
    target = max(1e-10, 10.0 * options.shooting_rtol) * abs(geo.impact_vx)
    accept = max(1e-8, 100.0 * options.shooting_rtol) * abs(geo.impact_vx)
    rel_step = max(1e-7, np.sqrt(options.shooting_rtol))
    with np.errstate(all="ignore"):
        for _ in range(12):   # Newton converges in a few steps when it converges at all
            r = residual(x)
            if np.max(np.abs(r)) < target:
                break
            jac = np.empty((3, 3))
            for j in range(3):
                h = rel_step * max(abs(x[j]), scale[j])
                step = np.zeros(3)
                step[j] = h
                jac[:, j] = (residual(x + step) - r) / h
            try:
                x = x - np.linalg.solve(jac, r)
            except np.linalg.LinAlgError:
                break
        r = residual(x)
    elapsed = time.perf_counter() - start
    if not np.all(np.isfinite(r)) or np.max(np.abs(r)) > accept:
        return MemberSolution(w, STATUS_FAILED, f"shooting did not converge (residual {np.max(np.abs(r)):.2e})",
                              geometry=geo, wall_time=elapsed)
    sol = integrate(x)
    sigma = np.linspace(0.0, 1.0, 401)
    state = sol.sol(sigma)
    state[3:] -= state[3, -1]  # x+(0) = 0 at the take-off point
    return MemberSolution(w, STATUS_CONVERGED, "converged", float(x[2]), sigma, state, geo,
                          elapsed, sol.t.size)


def member_quantities(member: MemberSolution, flow: Flow) -> dict:
    """Family variables of one converged member (names of the output contract)."""
    geo, phi = member.geometry, member.vertical_flux
    b = geo.boundary
    length = float(member.state[4, -1] - member.state[3, -1])
    sin_theta = float(b["sin_theta"])
    stress = phi * (geo.impact_vx - geo.rebound_vx)
    c_up, c_down = phi / geo.w, -phi / float(b["impact_vy"])
    return {
        "rebound_vy": geo.w,
        "rebound_vx": geo.rebound_vx, "rebound_speed": float(b["rebound_speed"]),
        "rebound_angle": float(np.degrees(np.arctan2(geo.w, geo.rebound_vx))),
        "impact_vx": geo.impact_vx, "impact_vy": float(b["impact_vy"]),
        "impact_speed": float(b["impact_speed"]),
        "impact_angle": float(np.degrees(np.arcsin(sin_theta))),
        "e": float(b["rebound_speed"] / b["impact_speed"]),
        "e_y": float(geo.w / (geo.flight_time - geo.w)),
        "flight_time": geo.flight_time,
        "apex_time": float(flight.apex_time(geo.w, geo.drag)),
        "jump_height": geo.height, "jump_length": length,
        "fluid_velocity_apex": float(member.state[2, 0]),
        "fluid_stress_bed": flow.Sh - stress, "particle_stress_bed": stress,
        "vertical_mass_flux": phi, "concentration_bed": c_up + c_down,
        "concentration_bed_ascending": c_up,
        "flux": phi * length, "hold_up": phi * geo.flight_time,
    }


def family_quantities(family) -> list[dict]:
    """member_quantities of every member of a NumericFamily ({} where it has no solution)."""
    return [member_quantities(m, family.flow)
            if m.geometry is not None and np.isfinite(m.vertical_flux) else {}
            for m in family.members]


def profiles(member: MemberSolution, flow: Flow, heights) -> dict:
    """Vertical profiles at y/H = heights (k,): U, xi_x+, xi_x-, mean xi_x, c, s, S."""
    geo, phi = member.geometry, member.vertical_flux
    sigma = np.sqrt(np.clip(1.0 - np.asarray(heights, float), 0.0, 1.0))
    from scipy.interpolate import CubicSpline

    order = np.argsort(member.sigma)
    spline = CubicSpline(member.sigma[order], member.state[:, order], axis=1)
    state = spline(sigma)
    zp, zm = apex_coordinates(sigma, geo.beta)
    with np.errstate(divide="ignore", invalid="ignore"):
        c_up = phi * geo.drag / (sigma * zp)
        c_down = -phi * geo.drag / (sigma * zm)
        mean_vx = (c_up * state[0] + c_down * state[1]) / (c_up + c_down)
    particle_stress = phi * (state[1] - state[0])
    return {"fluid_velocity": state[2], "particle_vx_ascending": state[0],
            "particle_vx_descending": state[1], "particle_vx": np.where(sigma > 0, mean_vx, state[0]),
            "concentration": c_up + c_down, "particle_stress": particle_stress,
            "fluid_stress": flow.Sh - particle_stress}


# ---------------------------------------------------------------------------- stability

def _flight_map_bc_jacobian():
    """d bc / d y at the apex (sigma = 0) and at the bed of the flight map's problem in the
    velocities: the branches meet at the apex (xi_x+ = xi_x-); xi_x+(0) given, U(0) = 0."""
    bc_a, bc_b = np.zeros((3, 3)), np.zeros((3, 3))
    bc_a[0, 0], bc_a[0, 1] = 1.0, -1.0
    bc_b[1, 0] = bc_b[2, 2] = 1.0
    return bc_a, bc_b


def flight_map_member(rebound_vx: float, w: float, hold_up: float, flow: Flow, law: ReboundLaw,
                      options: NumericOptions, guess: MemberSolution) -> tuple[float, MemberSolution]:
    """Impact velocity xi_x-(0) after one jump started with (rebound_vx, w) at fixed M:
    the fluid is re-solved for this (perturbed) trajectory, all particles alike, with
    Phi = M / t_f(w). Returns (impact_vx, solution)."""
    geo = guess.geometry if w == guess.w else Geometry.of(w, flow, law)
    phi = hold_up / geo.flight_time
    sigma, state = guess.sigma, guess.state[:VELOCITIES].copy()
    state[0] += (rebound_vx - guess.state[0, -1]) * sigma**2
    cap = options.concentration_cap

    def fun(rho, y):
        return 2.0 * rho * rhs(rho * rho, y, phi, geo, flow, cap)[:VELOCITIES]

    def fun_jac(rho, y):
        return 2.0 * rho * rhs_jacobian(rho * rho, y, phi, geo, flow, cap)[0][:VELOCITIES, :VELOCITIES]

    def bc(ya, yb):
        return np.array([ya[0] - ya[1], yb[0] - rebound_vx, yb[2]])

    bc_a, bc_b = _flight_map_bc_jacobian()

    # as in solve_member, but a member that needed the relaxed tolerance starts there: its
    # perturbed trajectories fail at the strict one too, each only after the mesh has grown
    # to max_nodes (4 s a solve at St = 400, Sh = 0.1: 90 % of the family's stability time)
    tolerances = (options.tolerance, 100.0 * options.tolerance)
    if guess.tolerance == tolerances[1]:
        tolerances = tolerances[1:]
    res = None
    for tol in tolerances:
        try:
            with np.errstate(all="ignore"):
                res = solve_bvp(fun, bc, np.sqrt(sigma), state, tol=tol,
                                max_nodes=options.max_nodes, fun_jac=_watched(fun_jac),
                                bc_jac=lambda ya, yb: (bc_a, bc_b))
        except MeshDiverges as err:
            res = None
            message = str(err)
            continue
        if res.success:
            break
    if res is None:
        return np.nan, MemberSolution(w, STATUS_FAILED, message, phi, geometry=geo)
    status = STATUS_CONVERGED if res.success else STATUS_FAILED
    sol = MemberSolution(w, status, res.message, phi, res.x**2, res.y, geo)
    return float(res.y[1, -1]), sol


def jump_map_numeric(state, hold_up, flow, law, options, guess) -> np.ndarray:
    """F(z; M) of the numerical model: z = (xi_x+(0), xi_y+(0)) -> the next rebound velocity,
    with the exact-angle rebound laws."""
    rebound_vx, w = float(state[0]), float(state[1])
    impact_vx, sol = flight_map_member(rebound_vx, w, hold_up, flow, law, options, guess)
    if not sol.converged:
        return np.array([np.nan, np.nan])
    impact_vy = w - sol.geometry.flight_time
    nx, ny = rebound_velocity(law, impact_vx, impact_vy, small_angle=False)
    return np.array([float(nx), float(ny)])


def _fd_step(member: MemberSolution, options: NumericOptions) -> float:
    """The relative FD step: ten times larger for a member solved at the relaxed tolerance
    (or by shooting), whose map values carry more solver noise."""
    return options.jacobian_fd_step * (1.0 if member.message == "converged" else 10.0)


def jacobian_discrepancy(jac, other) -> float:
    """The largest difference of an entry of two estimates of a stability Jacobian over
    max(max |J|, 1): the scale against which |eigenvalue| = 1 is judged."""
    return float(np.max(np.abs(jac - other)) / max(np.max(np.abs(jac)), 1.0))


def numeric_jacobian(member: MemberSolution, flow, law, options, check: bool = True):
    """Central-difference Jacobian of the numerical jump map at a member (re-solves) and,
    if check, its step-size check: jacobian_discrepancy with the step doubled (NaN
    without the check)."""
    z = np.array([member.geometry.rebound_vx, member.w])
    hold_up = member.vertical_flux * member.geometry.flight_time

    def fd(rel):
        return jacobian_finite_difference(
            lambda zz: jump_map_numeric(zz, hold_up, flow, law, options, member), z, rel)

    step = _fd_step(member, options)
    fine = fd(0.5 * step if check else step)
    if not check:
        return fine, np.nan
    return fine, jacobian_discrepancy(fine, fd(step))


def member_jacobian(member: MemberSolution, flow, law, options, check: bool = False):
    """The stability Jacobian of a converged member and its check (NaN without one): for a
    collocation member the implicit Jacobian, checked against central differences of
    re-solves; for a shot one (no collocation solution) central differences, checked by
    doubling their step."""
    if not np.isfinite(member.tolerance):
        return numeric_jacobian(member, flow, law, options, check)
    jac = implicit_jacobian(member, flow, law, options)
    if not check:
        return jac, np.nan
    return jac, jacobian_discrepancy(jac, numeric_jacobian(member, flow, law, options, False)[0])


def rebound_jacobian_exact(law: ReboundLaw, impact_vx: float, impact_vy: float,
                           rel_step: float = 1e-6) -> np.ndarray:
    """A = d(xi_x+, xi_y+) / d(xi_x-, xi_y-) of the exact-angle rebound laws, (2, 2): central
    differences of their closed form (smooth; truncation ~1e-12, round-off ~1e-10)."""
    return jacobian_finite_difference(
        lambda v: np.stack(rebound_velocity(law, v[..., 0], v[..., 1], small_angle=False), -1),
        np.array([impact_vx, impact_vy]), rel_step)


def implicit_jacobian(member: MemberSolution, flow: Flow, law: ReboundLaw,
                      options: NumericOptions) -> np.ndarray:
    """J = A B of the numerical jump map at a collocation member, without a re-solve: B from
    the derivative of its discrete collocation solution (on its own mesh) with respect to
    the take-off velocity (xi_x+(0), w) at fixed M (collocation.solution_sensitivity), A
    from rebound_jacobian_exact. Central differences of re-solves (numeric_jacobian)
    approximate the same derivative; they check it on every step_check_every-th member."""
    geo, phi, cap = member.geometry, member.vertical_flux, options.concentration_cap
    rho = np.sqrt(member.sigma)
    n = VELOCITIES
    y = member.state[:n]

    def fun(r, state):
        return 2.0 * r * rhs(r * r, state, phi, geo, flow, cap)[:n]

    def jac(r, state):
        return 2.0 * r * rhs_jacobian(r * r, state, phi, geo, flow, cap)[0][:n, :n]

    def dpar(r, state):   # the take-off velocity xi_x+(0) enters only the boundary rows
        return np.stack([np.zeros((n, r.size)),
                         2.0 * r * rhs_rebound_vy_derivative(r * r, state, phi, geo, flow, cap)[:n]], 1)

    r_mid, y_mid = collocation.midpoints(rho, y, fun(rho, y))
    bc_a, bc_b = _flight_map_bc_jacobian()
    bc_par = np.zeros((n, 2))
    bc_par[1, 0] = -1.0                                   # xi_x+(0) - rebound_vx = 0
    with np.errstate(all="ignore"):
        dy = collocation.solution_sensitivity(rho, jac(rho, y), jac(r_mid, y_mid), dpar(rho, y),
                                              dpar(r_mid, y_mid), bc_a, bc_b, bc_par)
    d_impact_vx = dy[1, :, -1]
    flight_b = np.array([[d_impact_vx[0], d_impact_vx[1]],
                         [0.0, 1.0 - float(flight.flight_time_derivative(geo.w, geo.drag))]])
    impact_vy = geo.w - geo.flight_time
    return rebound_jacobian_exact(law, geo.impact_vx, impact_vy) @ flight_b


# ---------------------------------------------------------------------------- the family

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


# ---------------------------------------------------------------------- error against cost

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
