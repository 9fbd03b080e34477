"""DC simulations: flight, fluid, multi-rate against uniform stepping, momentum balance,
bookkeeping and resuming (issue 5). Reference values come from closed forms, from
scipy's ODE integrator or from sums done here, not from the code under test."""
import math

import numpy as np
import pytest
from numba import njit
from scipy.integrate import solve_ivp

from saltpipe import io, stages
from saltpipe.dc import flight, fluid, kernel, run, stepping, touch
from saltpipe.dem.bed import make_bed
from saltpipe.dem.bounce import FLUID_TORQUE_CODES
from saltpipe.dem.contact import contact_time, pair_force
from saltpipe.params import ContactLaw, Flow
from saltpipe.pt import flight as pt_flight

ST, SH = 100.0, 0.05
C_D = 18.0 / ST
CONTACT = ContactLaw(k_n=1e7, gamma_n=181.8, gamma_t=181.8, mu=0.5)


@pytest.fixture(scope="module")
def bed():
    return make_bed("regular", 64)


def _particle(x, y, vx, vy, w=0.0, r=0.5):
    """Arrays of one particle, as the kernel holds them."""
    flags = np.zeros((1, kernel.N_FLAGS), dtype=np.int64)
    flags[0, kernel.F_PAST_APEX] = 1
    return dict(pos=np.array([[x, y]]), vel=np.array([[vx, vy]]), spin=np.array([w]),
                radius=np.array([r]), phase=np.zeros(1, np.int64), active=np.zeros((1, 8), np.int64),
                n_active=np.zeros(1, np.int64), book=np.zeros((1, kernel.N_BOOK)), flags=flags,
                jumps=np.zeros((64, kernel.N_JUMP)), n_jumps=np.zeros(1, np.int64),
                bounces=np.zeros((64, kernel.N_BOUNCE)), n_bounces=np.zeros(1, np.int64),
                counters=np.zeros(kernel.N_COUNTERS, np.int64), acc=np.zeros(1),
                audit=np.zeros(kernel.N_AUDIT))


def _advance(p, bed, t0, t1, U, dz=0.5, mode=kernel.MULTIRATE, flight_step=0.5, n_c=50,
             fluid_torque=None):
    """Advance the one particle p from t0 to t1 in the frozen profile U (node values);
    fluid_torque None leaves the argument out (the kernels' default, none)."""
    dt = contact_time(CONTACT.k_n, CONTACT.gamma_n, 1.0) / n_c
    z0 = bed.top
    args = (bed.x, bed.y, bed.radius, bed.period)
    torque = () if fluid_torque is None else (FLUID_TORQUE_CODES[fluid_torque],)
    if mode == kernel.MULTIRATE:
        stepping.advance_multirate(0, t0, t1, p["pos"], p["vel"], p["spin"], p["radius"], p["phase"],
                                  p["active"], p["n_active"], p["book"], p["flags"], *args, bed.top,
                                  CONTACT.kernel_array(), dt,
                                  10**8, flight_step, C_D, U, dz, ST, SH, z0, 0.0, p["jumps"],
                                  p["n_jumps"], p["bounces"], p["n_bounces"], p["counters"], True,
                                  p["acc"], p["audit"], 100_000, 20.0, kernel.SPEED_BOUND, *torque)
    else:
        stepping.advance_uniform(0, t0, t1, p["pos"], p["vel"], p["spin"], p["radius"], p["phase"],
                                p["book"], p["flags"], *args, bed.top, CONTACT.kernel_array(), dt, C_D, U, dz,
                                ST, SH, z0,
                                p["jumps"], p["n_jumps"], p["bounces"], p["n_bounces"],
                                p["counters"], True, p["acc"], p["audit"], *torque)
    return p


def _undisturbed(n_bins=800, dz=0.5):
    return ST * SH * np.arange(n_bins + 1) * dz


def test_closed_form_flight_is_the_analytical_flight():
    """dc.flight.state from the bed (U = G y) against Appendix A (A2-A3, A17)."""
    G, u0, w = ST * SH, 3.0, 20.0
    for t in (0.1, 1.0, 10.0, 30.0):
        x, y, vx, vy = flight.state(t, 0.0, 0.0, u0, w, C_D, 0.0, G)
        assert y == pytest.approx(float(pt_flight.height(t, w, C_D)), rel=1e-12, abs=1e-12)
        assert vy == pytest.approx(float(pt_flight.vertical_velocity(t, w, C_D)), rel=1e-12, abs=1e-12)
        assert vx == pytest.approx(float(pt_flight.horizontal_velocity(t, u0, w, G, C_D)), rel=1e-11)
        assert x == pytest.approx(float(pt_flight.horizontal_position(t, u0, w, G, C_D)), rel=1e-11)


def _ode_reference(state, t1, U, dz):
    def rhs(t, s):
        u, _ = fluid.velocity(s[1], U, dz, ST, SH)
        return [s[2], s[3], C_D * (u - s[2]), -1.0 - C_D * s[3]]
    sol = solve_ivp(rhs, (0.0, t1), state, method="DOP853", rtol=1e-12, atol=1e-12)
    return sol.y[:, -1]


def test_kernel_flight_in_the_undisturbed_profile_is_exact(bed):
    """One particle, no contacts: the multi-rate flight in U = St Sh y matches an
    independent ODE integration to round-off (the closed form is exact there)."""
    U = _undisturbed()
    z0 = bed.top
    p = _particle(10.0, z0 + 50.0, 40.0, 15.0)
    _advance(p, bed, 0.0, 12.0, U)
    ref = _ode_reference([10.0, 50.0, 40.0, 15.0], 12.0, U, 0.5)
    got = [p["pos"][0, 0], p["pos"][0, 1] - z0, p["vel"][0, 0], p["vel"][0, 1]]
    np.testing.assert_allclose(got, ref, rtol=1e-9, atol=1e-9)
    assert p["counters"][kernel.C_CONTACT_STEPS] == 0


def test_flight_step_error_falls_at_second_order(bed):
    """In a curved (frozen, piecewise-linear) profile the secant flight step is second
    order: halving the step divides the error by about 4."""
    dz = 0.5
    z = np.arange(801) * dz
    U = 60.0 * np.sqrt(z + 1.0) - 60.0        # concave, like a profile loaded near the bed
    z0 = bed.top
    start = [0.0, 20.0, 10.0, 12.0]
    ref = _ode_reference(start, 8.0, U, dz)
    errors = []
    for h in (0.4, 0.2, 0.1, 0.05):
        p = _particle(start[0], z0 + start[1], start[2], start[3])
        _advance(p, bed, 0.0, 8.0, U, dz=dz, flight_step=h)
        errors.append(abs(p["pos"][0, 0] - ref[0]) + abs(p["vel"][0, 0] - ref[2]))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 1.7), (errors, orders)


@pytest.mark.parametrize("sphere", [30, -30])
@pytest.mark.parametrize("speed", [0.05, 0.15, 0.36, 0.6, 1.0])
def test_a_slow_hop_that_leaves_a_sphere_and_falls_back_is_caught(bed, speed, sphere):
    """A particle leaving a bed sphere's surface slowly falls back onto the same sphere
    within one flight step: the touch search must find the re-entry (a Newton tolerance
    below round-off once let such hops tunnel into the bed). Reference: the sign change
    of the gap on a dense grid of the closed form, refined by scipy's brentq. Sphere -30
    lies left of x = 0, where unwrapped indices are negative: once a touch there read as
    none (the search took -1 for "no sphere") or as a non-finite flight (-2), and a DC
    particle moving upstream of its start stalled or fell through the bed."""
    from scipy.optimize import brentq
    from saltpipe.dem.bounce import NO_SPHERE, sphere_centre

    r, u0, g = 0.46, 0.705, 2.15
    cx, cy, j = sphere_centre(sphere, bed.x, bed.y, bed.period)
    reach = r + bed.radius[j]
    for angle_deg in range(60, 121, 5):   # where on the top of sphere 30 it leaves
        angle = math.radians(angle_deg)
        # on the surface to round-off, as a contact phase leaves it; moving out at 17 deg
        # to the normal, downstream
        x = cx + (reach - 4e-15) * math.cos(angle)
        y = cy + (reach - 4e-15) * math.sin(angle)
        vx, vy = speed * math.cos(angle - 0.3), speed * math.sin(angle - 0.3)

        def gap(t, u):
            bx, by, k = sphere_centre(u, bed.x, bed.y, bed.period)
            px, py, _, _ = flight.state(t, x, y, vx, vy, C_D, u0, g)
            return math.hypot(px - bx, py - by) - (r + bed.radius[k])

        ts = np.linspace(1e-7, 3.0, 6001)
        hits = []
        for u in (sphere - 1, sphere, sphere + 1):
            gaps = np.array([gap(t, u) for t in ts])
            first = int(np.argmax(gaps < 0.0))
            if first > 0:
                hits.append((brentq(gap, ts[first - 1], ts[first], args=(u,), xtol=1e-14), u))
        t_ref, u_ref = min(hits)      # (every one of these hops lands within t = 3)
        # the kernel's steps: up to the apex, then down
        t_apex = flight.apex_time(vy, C_D)
        t_hit, u_hit = touch.first_touch(x, y, vx, vy, C_D, u0, g, t_apex, r, bed.x,
                                           bed.y, bed.radius, bed.period, bed.top + r)
        if u_hit == NO_SPHERE:
            xa, ya, vxa, _ = flight.state(t_apex, x, y, vx, vy, C_D, u0, g)
            t_hit, u_hit = touch.first_touch(xa, ya, vxa, 0.0, C_D, u0 + g * (ya - y), g,
                                               3.0, r, bed.x, bed.y, bed.radius, bed.period,
                                               bed.top + r)
            t_hit += t_apex
        assert (u_hit, angle_deg) == (u_ref, angle_deg)
        assert abs(t_hit - t_ref) < 1e-9, angle_deg


SOLVES = {"full": fluid.solve, "sparse": fluid.solve_sparse}


@pytest.mark.parametrize("solve", SOLVES)
def test_fluid_profile_from_a_manufactured_force(solve):
    """A uniform drag density f on 0 < z < Z, independent of U (b only): S = Sh - f (Z - z)
    below Z, U = St (Sh z - f (Z z - z^2 / 2)); the trapezoidal rule is exact for it (the
    sparse solve: the 20 empty bins above Z in closed form)."""
    n, dz, area = 40, 0.5, 100.0
    Z, f = 10.0, 0.02
    moments = np.zeros((4, n))
    # G_k = -(C_D / area) b_k = f dz on bins below Z
    moments[fluid.B, : int(Z / dz)] = -f * dz * area / C_D
    U, S = np.zeros(n + 1), np.zeros(n + 1)
    total = SOLVES[solve](moments, C_D, area, ST, SH, dz, U, S)
    z = np.arange(n + 1) * dz
    S_exact = np.where(z < Z, SH - f * (Z - z), SH)
    U_exact = ST * np.where(z < Z, SH * z - f * (Z * z - z**2 / 2), SH * z - f * Z**2 / 2)
    np.testing.assert_allclose(S, S_exact, atol=1e-14)
    np.testing.assert_allclose(U, U_exact, rtol=1e-12, atol=1e-12)
    assert total == pytest.approx(f * Z, rel=1e-12)


@pytest.mark.parametrize("solve", SOLVES)
@pytest.mark.parametrize("empty", [(), (0, 1, 2), (5, 6, 7, 8, 9, 10, 20, 28, 29)])
def test_fluid_solve_satisfies_its_equations_with_implicit_drag(solve, empty):
    """With drag depending on U (a0, a1 > 0), the tridiagonal solve satisfies (2.15) and
    the trapezoidal (2.16) exactly: checked against a dense solve built here, with some
    bins empty (the sparse solve's closed-form stretches, at the bottom, inside and at the
    top)."""
    rng = np.random.default_rng(3)
    n, dz, area = 30, 0.5, 200.0
    m = np.zeros((4, n))
    m[fluid.A0], m[fluid.A1] = rng.uniform(0, 3, n), rng.uniform(0, 3, n)
    m[fluid.B] = rng.uniform(-10, 60, n)
    m[:, list(empty)] = 0.0
    U, S = np.zeros(n + 1), np.zeros(n + 1)
    SOLVES[solve](m, C_D, area, ST, SH, dz, U, S)
    kappa = C_D / area
    # unknowns U_1..U_n: U_{i+1} - U_i = St dz (S_i + S_{i+1}) / 2, S_i = Sh - sum_{k>=i} G_k
    A = np.zeros((n, n))
    rhs = np.zeros(n)

    def G_row(k):   # G_k as coefficients on (U_0..U_n) and a constant
        row = np.zeros(n + 1)
        row[k], row[k + 1] = kappa * m[fluid.A0, k], kappa * m[fluid.A1, k]
        return row, -kappa * m[fluid.B, k]

    for i in range(n):
        coef = np.zeros(n + 1)
        const = 0.0
        coef[i + 1] += 1.0
        coef[i] -= 1.0
        for node in (i, i + 1):   # - St dz / 2 * S_node, S_node = Sh - sum_{k >= node} G_k
            const -= ST * dz / 2 * SH
            for k in range(node, n):
                row, c0 = G_row(k)
                coef += ST * dz / 2 * row
                const += ST * dz / 2 * c0
        A[i] = coef[1:]
        rhs[i] = -const
    np.testing.assert_allclose(U[1:], np.linalg.solve(A, rhs), rtol=1e-10, atol=1e-10)


def test_fluid_solved_below_the_highest_particle_is_the_full_solve():
    """fluid.solve_to (the bins above the highest particle are the closed form) gives the
    full grid's solve to round-off (that of the full elimination over 4000 rows, ~1e-11),
    on every node."""
    rng = np.random.default_rng(4)
    n, top, dz, area = 4000, 57, 0.5, 1024.0
    m = np.zeros((4, n))
    m[fluid.A0, :top], m[fluid.A1, :top] = rng.uniform(0, 3, top), rng.uniform(0, 3, top)
    m[fluid.B, :top] = rng.uniform(-10, 60, top)
    U, S = np.zeros(n + 1), np.zeros(n + 1)
    total = fluid.solve(m, C_D, area, ST, SH, dz, U, S)
    for cut in (top, top + 1, top + 40, n):
        U2, S2 = np.full(n + 1, np.nan), np.full(n + 1, np.nan)
        total2 = fluid.solve_to(cut, m, C_D, area, ST, SH, dz, U2, S2)
        np.testing.assert_allclose(U2, U, rtol=1e-10, atol=1e-12 * U[-1])   # (round-off of the 4000-row elimination)
        np.testing.assert_allclose(S2, S, rtol=0, atol=1e-10 * SH)
        assert total2 == pytest.approx(total, rel=1e-9)


def test_the_sparse_solve_is_the_full_solve_on_a_tall_thin_column():
    """300 occupied bins of 12000 (the collisions study's column: most particles in the
    layer, a few thousands of d up): the sparse solve gives the full solve's U and S to
    the round-off of the full elimination; with no empty bin it is the same operations,
    bit for bit."""
    rng = np.random.default_rng(6)
    n, dz, area = 12000, 0.5, 5120.0
    m = np.zeros((4, n))
    for k in np.concatenate([rng.integers(0, 300, 250), rng.integers(300, n, 50), [n - 1]]):
        m[:, k] += rng.uniform(0, 2), rng.uniform(0, 2), rng.uniform(-10, 400), 1.0
    U, S, U2, S2 = (np.full(n + 1, np.nan) for _ in range(4))
    total = fluid.solve(m, C_D, area, ST, SH, dz, U, S)
    total2 = fluid.solve_sparse(m, C_D, area, ST, SH, dz, U2, S2)
    np.testing.assert_allclose(U2, U, rtol=1e-11, atol=1e-12 * U[-1])
    np.testing.assert_allclose(S2, S, rtol=0, atol=1e-10 * SH)
    assert total2 == pytest.approx(total, rel=1e-10)
    dense = m[:, :300].copy()
    dense[:3] += 1.0
    for a, b in ((U, U2), (S, S2)):
        a[:], b[:] = np.nan, np.nan
    fluid.solve(dense, C_D, area, ST, SH, dz, U[:301], S[:301])
    fluid.solve_sparse(dense, C_D, area, ST, SH, dz, U2[:301], S2[:301])
    np.testing.assert_array_equal(U2[:301], U[:301])
    np.testing.assert_array_equal(S2[:301], S[:301])


def test_a_collision_free_run_with_the_sparse_solve_follows_the_full_solves(bed):
    """dc.fluid_solve = sparse without collisions (its own kernel): over 2 time units from
    the same state the profile and the particles are the full solve's to round-off."""
    states = {}
    for solve in ("full", "sparse"):
        opts = _short_options(fluid_solve=solve)
        states[solve] = run.initial_state(3.1e-2, Flow(ST, SH), opts, bed, 7)
        run.advance_state(states[solve], 8, Flow(ST, SH), opts, bed, CONTACT)
    full, sparse = states["full"], states["sparse"]
    np.testing.assert_allclose(sparse.U, full.U, rtol=0, atol=1e-11 * full.U.max())
    np.testing.assert_allclose(sparse.pos, full.pos, rtol=0, atol=1e-9)


@pytest.mark.parametrize("changes", [{}, {"collisions": "count", "fluid_solve": "sparse"}])
def test_kernel_profile_is_the_full_solve_of_its_moments(bed, changes):
    """After a kernel call (which solves only below the highest particle), U and S on the
    whole grid are the full-grid solve of the moments it used, also with dc.fluid_solve =
    sparse (in the collision kernel, which takes it as an argument; a collision-free run
    with it compiles a kernel of its own)."""
    opts = _short_options(averaging_time=50.0, max_time=100.0, **changes)
    state = run.initial_state(1.2e-2, Flow(ST, SH), opts, bed, 5)
    for _ in range(3):
        run.advance_state(state, 100, Flow(ST, SH), opts, bed, CONTACT)
        U, S = np.zeros_like(state.U), np.zeros_like(state.S)
        fluid.solve(state.moments, C_D, opts.domain_length, ST, SH, opts.bin_height, U, S)
        np.testing.assert_allclose(state.U, U, rtol=1e-10, atol=1e-12 * U[-1])   # (round-off of the 4000-row elimination)
        np.testing.assert_allclose(state.S, S, rtol=0, atol=1e-10 * SH)


def _first_bounce(bed, mode, n_c, fluid_torque=None, w=0.0):
    U = _undisturbed()
    p = _particle(bed.x[10] + 0.23, bed.top + 3.0, 6.0, -4.0, w=w)
    t = 0.0
    while p["n_bounces"][0] == 0 and t < 20.0:
        _advance(p, bed, t, t + 0.5, U, mode=mode, n_c=n_c, fluid_torque=fluid_torque)
        t += 0.5
    b = p["bounces"][0]
    return b, p


@pytest.mark.parametrize("fluid_torque, w", [(None, 0.0), ("stokes", -30.0)])
def test_multirate_and_uniform_agree_on_a_single_impact(bed, fluid_torque, w):
    """The same impact in the same frozen profile: multi-rate (closed-form flight,
    event-located touch) and uniform fine stepping give the same impact and rebound to
    the fine step's accuracy (uniform: first order in dt from its unlocated touch); with
    the fluid torque too (its spin at the touch has relaxed from w towards -U'/2)."""
    b_m, pm = _first_bounce(bed, kernel.MULTIRATE, 50, fluid_torque, w)
    b_u, pu = _first_bounce(bed, kernel.UNIFORM, 400, fluid_torque, w)
    K = kernel
    impact_m = np.array([b_m[K.K_IVX], b_m[K.K_IVY]])
    impact_u = np.array([b_u[K.K_IVX], b_u[K.K_IVY]])
    rebound_m = np.array([b_m[K.K_RVX], b_m[K.K_RVY], b_m[K.K_RW] * 0.5])
    rebound_u = np.array([b_u[K.K_RVX], b_u[K.K_RVY], b_u[K.K_RW] * 0.5])
    np.testing.assert_allclose(impact_m, impact_u, atol=2e-3 * np.abs(impact_m).max())
    np.testing.assert_allclose(rebound_m, rebound_u, atol=1e-2 * np.abs(rebound_m).max())
    if fluid_torque:   # the spin at the touch: relaxed in flight, the same in both modes
        assert abs(b_m[K.K_IW]) < 0.9 * abs(w)
        assert b_u[K.K_IW] == pytest.approx(b_m[K.K_IW], rel=2e-3)
    assert pm["counters"][kernel.C_FINE_STEPS] == 0 and pu["counters"][kernel.C_FINE_STEPS] > 10**5
    # the uniform mode converges to the multirate result as its step falls
    b_u2, _ = _first_bounce(bed, kernel.UNIFORM, 100, fluid_torque, w)
    err = [np.abs(np.array([b[K.K_RVX], b[K.K_RVY]]) - rebound_m[:2]).max() for b in (b_u2, b_u)]
    assert err[1] < err[0]


@njit
def _brute_force_verlet(x, y, vx, vy, w, r, t_end, dt, bx, by, br, period, law, c_d, U, dz, z0):
    """The uniform mode's step written out with a contact search over every bed sphere
    within 8 spacings (not a neighbour list): positions, velocities, spin and the count
    of steps with a contact."""
    mass = (2.0 * r) ** 3
    inertia = 0.1 * mass * (2.0 * r) ** 2
    n = bx.shape[0]

    def force(x, y, vx, vy, w):
        fx, fy, torque, touching = 0.0, -mass, 0.0, 0
        base = int(math.floor(x / period)) * n + int(np.searchsorted(bx, x % period)) - 8
        for u in range(base, base + 16):            # ascending unwrapped index
            j = u % n
            cx, cy = bx[j] + (u - j) // n * period, by[j]
            dx, dy = x - cx, y - cy
            if dx * dx + dy * dy < (r + br[j]) ** 2:
                touching += 1
                dist = math.hypot(dx, dy)
                nx, ny = dx / dist, dy / dist
                f_n, f_t = pair_force(r + br[j] - dist, vx * nx + vy * ny, -vx * ny + vy * nx - r * w, law)
                fx += f_n * nx - f_t * ny
                fy += f_n * ny + f_t * nx
                torque -= r * f_t
        u_f, _ = fluid.velocity(y - z0, U, dz, ST, SH)
        return fx / mass + c_d * (u_f - vx), fy / mass - c_d * vy, torque / inertia, touching

    ax, ay, al, _ = force(x, y, vx, vy, w)
    t, in_contact = 0.0, 0
    while t < t_end - 1e-12:
        h = min(dt, t_end - t)
        hx, hy, hw = vx + 0.5 * h * ax, vy + 0.5 * h * ay, w + 0.5 * h * al
        x, y = x + h * hx, y + h * hy
        ax, ay, al, touching = force(x, y, vx + h * ax, vy + h * ay, w + h * al)
        vx, vy, w = hx + 0.5 * h * ax, hy + 0.5 * h * ay, hw + 0.5 * h * al
        in_contact += touching > 0
        t += h
    return np.array([x, y, vx, vy, w]), in_contact


def test_the_uniform_modes_neighbour_list_finds_every_contact():
    """The uniform mode checks contacts against a neighbour list of four bed spheres,
    rebuilt when the particle passes a sphere's centre: on a random bed (diameters 0.7-1.3)
    a particle hopping along it in a weak shear for 8 time units, with several touches on
    different spheres and across the period's seam, follows the same path as a search over
    every sphere near it at every step."""
    the_bed = make_bed("random", 16, polydispersity=0.3, seed=4)
    U = 0.2 * _undisturbed()
    dt = contact_time(CONTACT.k_n, CONTACT.gamma_n, 1.0) / 50
    start = (the_bed.period - 3.0, the_bed.top + 0.55, 4.0, -0.2, 0.0)
    p = _particle(*start)
    _advance(p, the_bed, 0.0, 8.0, U, mode=kernel.UNIFORM)
    ref, in_contact = _brute_force_verlet(*start, 0.5, 8.0, dt, the_bed.x, the_bed.y,
                                          the_bed.radius, the_bed.period,
                                          CONTACT.kernel_array(), C_D, U, 0.5, the_bed.top)
    got = np.array([*p["pos"][0], *p["vel"][0], p["spin"][0]])
    assert got[0] > the_bed.period + 5.0                     # past the seam, 12 d on
    assert p["counters"][kernel.C_TOUCHES] >= 3 and in_contact > 100
    np.testing.assert_allclose(got, ref, rtol=1e-9, atol=1e-9)


def test_bounces_do_not_create_energy(bed):
    """Over many impacts in a frozen profile, a bounce never leaves with more kinetic
    (translational + rotational, I = m d^2 / 10) energy than it arrived with: contacts
    only dissipate."""
    U = _undisturbed()
    rng = np.random.default_rng(5)
    worst = 0.0
    for _ in range(40):
        p = _particle(rng.uniform(0, 60), bed.top + 2.0, rng.uniform(5, 150), -rng.uniform(1, 5),
                      w=-rng.uniform(0, 300))
        _advance(p, bed, 0.0, 3.0, U)
        b = p["bounces"][: p["n_bounces"][0]]
        K = kernel
        for row in b:
            e_in = 0.5 * (row[K.K_IVX] ** 2 + row[K.K_IVY] ** 2) + 0.05 * row[K.K_IW] ** 2
            e_out = 0.5 * (row[K.K_RVX] ** 2 + row[K.K_RVY] ** 2) + 0.05 * row[K.K_RW] ** 2
            worst = max(worst, e_out / e_in)
    assert worst < 1.0 + 1e-3


def _short_options(**changes):
    base = dict(domain_length=512.0, averaging_time=200.0, max_time=600.0, transient_min=50.0,
                steady_window=50.0, block_time=25.0, checkpoint_interval=50.0,
                progress_interval=1e9)
    base.update(changes)
    return run.DCOptions(**base)


@pytest.fixture(scope="module")
def short_run(bed):
    return run.simulate(ST, SH, 1.2e-2, _short_options(), bed, CONTACT, seed=3)


def test_particle_count_and_hold_up_bookkeeping(short_run):
    s = short_run["scalars"]
    opts = _short_options()
    # the seed's diameter draws (uniform in [1 - p, 1 + p]), as many as make the hold-up,
    # their volume pi d^3 / 6 per bed area (domain x 1 d), nearest the target
    p, n = opts.polydispersity, s["n_particles"]
    d = np.random.default_rng(3).uniform(1 - p, 1 + p, n + 1)
    hold_up = [np.pi / 6 * np.sum(d[:k] ** 3) / opts.domain_length for k in (n - 1, n, n + 1)]
    assert s["hold_up"] == pytest.approx(hold_up[1], rel=1e-12)
    assert abs(hold_up[1] - 1.2e-2) <= min(abs(hold_up[0] - 1.2e-2), abs(hold_up[2] - 1.2e-2))
    assert s["hold_up_deviation"] == pytest.approx(hold_up[1] / 1.2e-2 - 1, rel=1e-9)
    assert abs(n - run.particle_count(1.2e-2, opts)) <= 3     # (the expected count's)
    # every fluid update saw the whole hold-up (no particle lost or gained)
    assert np.allclose(short_run["series"][:, 2], s["hold_up"], rtol=1e-12)
    assert short_run["meta"]["dropped_records"] == 0


def test_momentum_balance(short_run):
    """Time-averaged, the drag per unit bed area the fluid solve reports (s(0) = Sh - S(0))
    equals the horizontal momentum the particles give the bed per unit area and time,
    within the statistical error; the particle-side drag agrees too."""
    s = short_run["scalars"]
    err = math.hypot(s["particle_stress_bed_err"], s["bed_momentum_rate_err"])
    assert abs(s["particle_stress_bed"] - s["bed_momentum_rate"]) < 3 * err + 0.05 * s["bed_momentum_rate"]
    assert abs(s["drag_rate"] - s["bed_momentum_rate"]) < 3 * math.hypot(
        s["drag_rate_err"], s["bed_momentum_rate_err"]) + 0.02 * s["bed_momentum_rate"]
    assert s["bed_momentum_rate"] > 0 and s["flux"] > 0


def test_jump_records_are_consistent(short_run):
    j = short_run["jumps"]
    assert j["end_time"].size > 50
    assert np.all(j["height"] >= -1e-9) and np.all(j["flight_time"] > 0)
    assert np.all(j["impact_vy"] < 0) and np.all(j["rebound_vy"] > 0)
    np.testing.assert_array_equal(j["family"], (j["height"] >= 15.0).astype(np.int8))
    assert np.all(j["length"] > 0)   # the flow carries every jump downstream


def test_a_run_and_its_case_file_say_their_case_in_coordinates(short_run, check_case_file):
    run_ds = check_case_file(io.dc_run_dataset(short_run, {}), "St100_Sh0.05", ST, SH)
    assert "hold_up_target" in run_ds.coords and run_ds["hold_up_target"].dims == ()
    assert run_ds["hold_up_target"].item() == 1.2e-2
    case = check_case_file(io.dc_case_dataset([run_ds], {}), "St100_Sh0.05", ST, SH)
    assert case["flux"].dims == ("hold_up_target",)
    assert case["flux"].values.tolist() == [short_run["scalars"]["flux"]]


@pytest.fixture(scope="module")
def resume_reference(bed):
    """An uninterrupted run to resume against, with its options and chunk length."""
    opts = _short_options(averaging_time=100.0, max_time=300.0)
    return opts, run.simulate(ST, SH, 4e-3, opts, bed, CONTACT, seed=9)


def _phase_chunks(whole, block):
    """Chunk counts after which to interrupt: in the transient, at the chunk whose end
    detects the steady state, the first averaging chunk, mid-averaging, right after the
    first checkpoint, and the last chunk before the end."""
    steady = int(round(whole["meta"]["steady_time"] / block))
    end = int(round(whole["meta"]["end_time"] / block))
    assert 2 < steady < end - 2      # (the phases are distinct in this run)
    return {"transient": 1, "steady detection": steady, "first averaging chunk": steady + 1,
            "mid-averaging": (steady + end) // 2, "after a checkpoint": 2,
            "before the end": end - 1}


@pytest.mark.parametrize("phase", ["transient", "steady detection", "first averaging chunk",
                                   "mid-averaging", "after a checkpoint", "before the end"])
def test_kill_and_resume_is_bit_identical(bed, tmp_path, resume_reference, phase, caplog):
    """A run interrupted in any phase and resumed from its checkpoint ends with every
    output equal, bit for bit, to the uninterrupted run's (wall-clock time excepted)."""
    opts, whole = resume_reference
    chunks = _phase_chunks(whole, opts.block_time)[phase]
    ck = tmp_path / "run.checkpoint.npz"
    with pytest.raises(stages.Interrupted):
        stages.simulate_with_checkpoints(ST, SH, 4e-3, opts, bed, CONTACT, seed=9, checkpoint=ck,
                                         key="k", interrupt_after=chunks)
    assert ck.exists() and not list(tmp_path.glob(".*tmp*"))
    with caplog.at_level("INFO", logger="saltpipe"):
        resumed = stages.simulate_with_checkpoints(ST, SH, 4e-3, opts, bed, CONTACT, seed=9,
                                                   checkpoint=ck, key="k")
    assert f"resuming from {ck} at t = {chunks * opts.block_time:g}" in caplog.text
    assert not ck.exists() and not list(tmp_path.glob("*.corrupt"))
    for part in ("scalars", "profiles", "jumps", "bounces"):
        assert set(whole[part]) == set(resumed[part])
        for name, value in whole[part].items():
            np.testing.assert_array_equal(np.asarray(value), np.asarray(resumed[part][name]),
                                          err_msg=f"{part}.{name}")
    np.testing.assert_array_equal(whole["series"], resumed["series"])
    np.testing.assert_array_equal(whole["height"], resumed["height"])
    meta_w = {k: v for k, v in whole["meta"].items() if k != "wall_time"}
    meta_r = {k: v for k, v in resumed["meta"].items() if k != "wall_time"}
    assert meta_w == meta_r


def _truncate(path):
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])


def _empty(path):
    path.write_bytes(b"")


def _flip_a_byte_of_the_arrays(path):
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0xFF           # inside the stored (uncompressed) array data
    path.write_bytes(bytes(data))


def _foreign_npz(path):
    np.savez(path, x=np.arange(3))


def _not_a_zip(path):
    path.write_text("not a checkpoint\n")


def _inconsistent_arrays(path):
    """A file that reads and whose checksum matches, but whose arrays make no State."""
    from saltpipe.io.checkpoint import _checksum

    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files if k not in ("key", "checksum")}
        key = str(data["key"])
    arrays["vel"] = arrays["vel"][:-1]
    np.savez(path, key=np.array(key), checksum=np.array(_checksum(arrays)), **arrays)


@pytest.mark.parametrize("damage", [_truncate, _empty, _flip_a_byte_of_the_arrays, _foreign_npz,
                                    _not_a_zip, _inconsistent_arrays])
def test_a_broken_checkpoint_is_moved_aside_and_the_run_starts_afresh(
        bed, tmp_path, resume_reference, damage, caplog):
    """A checkpoint that does not verify is never resumed: it is moved to .corrupt with a
    warning saying why, and the run starts afresh and ends as an uninterrupted one."""
    opts, whole = resume_reference
    ck = tmp_path / "run.checkpoint.npz"
    with pytest.raises(stages.Interrupted):
        stages.simulate_with_checkpoints(ST, SH, 4e-3, opts, bed, CONTACT, seed=9, checkpoint=ck,
                                         key="k", interrupt_after=3)
    damage(ck)
    with caplog.at_level("WARNING", logger="saltpipe.dc"):
        again = stages.simulate_with_checkpoints(ST, SH, 4e-3, opts, bed, CONTACT, seed=9,
                                                 checkpoint=ck, key="k")
    assert (tmp_path / "run.checkpoint.npz.corrupt").exists() and not ck.exists()
    assert "does not verify" in caplog.text and "starting afresh" in caplog.text
    np.testing.assert_array_equal(whole["series"], again["series"])
    assert whole["scalars"]["flux"] == again["scalars"]["flux"]


def test_a_checkpoint_of_other_settings_is_not_resumed(bed, tmp_path, resume_reference, caplog):
    opts, whole = resume_reference
    ck = tmp_path / "run.checkpoint.npz"
    with pytest.raises(stages.Interrupted):
        stages.simulate_with_checkpoints(ST, SH, 4e-3, opts, bed, CONTACT, seed=9, checkpoint=ck,
                                         key="other", interrupt_after=3)
    with caplog.at_level("WARNING", logger="saltpipe.dc"):
        again = stages.simulate_with_checkpoints(ST, SH, 4e-3, opts, bed, CONTACT, seed=9,
                                                 checkpoint=ck, key="k")
    assert "other settings" in caplog.text
    np.testing.assert_array_equal(whole["series"], again["series"])


def test_a_second_process_on_the_same_run_stops_at_once(bed, tmp_path):
    """Two real processes: while one holds a run's lock, the other's
    simulate_with_checkpoints stops with io.RunLocked before touching the checkpoint; once
    the first exits, the run goes."""
    import subprocess
    import sys
    import time

    from saltpipe import io

    ck = tmp_path / "M0.004.checkpoint.npz"
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time\nfrom saltpipe import io\n"
         f"with io.run_lock({str(ck)!r}):\n    print('locked', flush=True)\n    time.sleep(30)"],
        stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        start = time.perf_counter()
        with pytest.raises(io.RunLocked, match="another process is running this DC run"):
            stages.simulate_with_checkpoints(ST, SH, 4e-3, _short_options(), bed, CONTACT, seed=9,
                                             checkpoint=ck, key="k")
        assert time.perf_counter() - start < 1.0 and not ck.exists()
    finally:
        holder.kill()
        holder.wait()
    assert (tmp_path / "M0.004.lock").exists()
    with io.run_lock(ck):       # released with its process
        pass


def test_a_resting_particle_is_frozen_and_costs_nothing(bed):
    """A particle at rest in a pocket of the regular bed, with a drag too weak to roll it
    out (C_D U < tan 30 deg), is frozen: no contact steps once frozen."""
    U = _undisturbed()           # C_D U(0.37) = 0.33 < tan(30 deg) = 0.577
    x = 0.5 * (bed.x[10] + bed.x[11])
    y = bed.y[10] + math.sqrt(1.0 - 0.25) + 1e-7
    p = _particle(x, y, 0.0, -1e-3)
    dt = contact_time(CONTACT.k_n, CONTACT.gamma_n, 1.0) / 50
    for t in np.arange(0.0, 20.0, 0.5):
        stepping.advance_multirate(0, t, t + 0.5, p["pos"], p["vel"], p["spin"], p["radius"],
                                  p["phase"], p["active"], p["n_active"], p["book"], p["flags"],
                                  bed.x, bed.y, bed.radius, bed.period, bed.top, CONTACT.kernel_array(), dt, 10**8, 0.5,
                                  C_D, U, 0.5, ST, SH, bed.top, 0.01, p["jumps"], p["n_jumps"],
                                  p["bounces"], p["n_bounces"], p["counters"], True, p["acc"],
                                  p["audit"], 100_000, 20.0, kernel.SPEED_BOUND)
        if p["phase"][0] == kernel.FROZEN:
            break
    assert p["phase"][0] == kernel.FROZEN
    steps = p["counters"][kernel.C_CONTACT_STEPS]
    assert steps < 0.5 * 20.0 / dt
    # a strong drag rolls it out: the pocket no longer holds
    assert not stepping.pocket_holds(p["pos"][0, 0], p["pos"][0, 1], 0.5, p["active"][0],
                                    p["n_active"][0], bed.x, bed.y, bed.period, 0.6)
    assert stepping.pocket_holds(p["pos"][0, 0], p["pos"][0, 1], 0.5, p["active"][0],
                                p["n_active"][0], bed.x, bed.y, bed.period, 0.5)


def test_bad_dc_settings_fail_clearly(bed):
    with pytest.raises(run.DCError, match="block_time"):
        run.simulate(ST, SH, 1e-3, _short_options(block_time=0.3, fluid_interval=0.5), bed,
                     CONTACT, seed=1)
    with pytest.raises(run.DCError, match="do not fit"):
        run.simulate(ST, SH, 0.5, _short_options(domain_length=64.0), bed, CONTACT, seed=1)


# --- fluid torque (dc.fluid_torque) --------------------------------------------------------
SPIN_RATE = 10.0 / 3.0 * C_D        # (10/3) C_D = 60/St


def _high_flight(w, U, mode, n_c=50, fluid_torque="stokes", t1=12.0):
    """A particle flying high above the bed (no contact) from t = 0 to t1 in the frozen U."""
    p = _particle(10.0, 60.0, 30.0, 12.0, w=w)
    _advance(p, _BED, 0.0, t1, U, mode=mode, n_c=n_c, fluid_torque=fluid_torque)
    assert p["counters"][kernel.C_TOUCHES] == 0
    return p


_BED = make_bed("regular", 64)


@pytest.mark.parametrize("mode", [kernel.MULTIRATE, kernel.UNIFORM])
def test_fluid_torque_decays_the_spin_in_still_fluid(mode):
    """U = 0: w(t) = w0 exp(-(10/3) C_D t), exactly in the multi-rate flight, to the fine
    step's second-order error in the uniform mode."""
    U = np.zeros(801)                   # still fluid up to z = 400
    p = _high_flight(-40.0, U, mode)
    exact = -40.0 * math.exp(-SPIN_RATE * 12.0)
    tol = 1e-13 if mode == kernel.MULTIRATE else 1e-9
    assert p["spin"][0] == pytest.approx(exact, rel=tol)


def test_uniform_mode_spin_error_falls_as_dt_squared():
    """The uniform mode's velocity Verlet (force at the predicted velocity) is second order
    in dt for the spin's linear decay: halving dt divides the error by 4."""
    U = np.zeros(801)
    exact = -40.0 * math.exp(-SPIN_RATE * 4.0)
    errors = [abs(_high_flight(-40.0, U, kernel.UNIFORM, n_c=n_c, t1=4.0)["spin"][0] - exact)
              for n_c in (1, 2, 4)]    # dt = t_c / n_c, t_c ~ 1e-3
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(orders, 2.0, atol=0.05), (errors, orders)


@pytest.mark.parametrize("mode", [kernel.MULTIRATE, kernel.UNIFORM])
def test_fluid_torque_relaxes_the_spin_to_half_the_vorticity_in_uniform_shear(mode):
    """The undisturbed profile U = St Sh y: the spin relaxes from w0 to -U'/2 = -St Sh / 2,
    w(t) = -G/2 + (w0 + G/2) exp(-(10/3) C_D t) (exact in the flight's linear profile)."""
    G = ST * SH
    p = _high_flight(10.0, _undisturbed(), mode)
    exact = -G / 2 + (10.0 + G / 2) * math.exp(-SPIN_RATE * 12.0)
    tol = 1e-12 if mode == kernel.MULTIRATE else 1e-8
    assert p["spin"][0] == pytest.approx(exact, rel=tol)
    assert p["spin"][0] == pytest.approx(-G / 2, rel=1e-2)


@pytest.mark.parametrize("mode", [kernel.MULTIRATE, kernel.UNIFORM])
def test_fluid_torque_does_not_change_the_flight(mode):
    """The torque acts on the spin only: a flight with it is the flight without it, to the
    bit; and without it (none, or the argument left out) the spin is exactly kept."""
    U = _undisturbed()
    on = _high_flight(-40.0, U, mode, n_c=10)
    off = _high_flight(-40.0, U, mode, n_c=10, fluid_torque="none")
    default = _high_flight(-40.0, U, mode, n_c=10, fluid_torque=None)
    for p in (off, default):
        np.testing.assert_array_equal(on["pos"], p["pos"])
        np.testing.assert_array_equal(on["vel"], p["vel"])
        assert p["spin"][0] == -40.0
    assert on["spin"][0] != -40.0


def _none_is_the_kernel_without_the_argument(monkeypatch, bed, opts, hold_up, seed):
    """A DC run with fluid_torque = none, and the same run with the kernel called without
    the fluid_torque argument (numba then compiles the branch away: the code of eq. 2.13
    alone): every output bit-identical."""
    runs = [run.simulate(ST, SH, hold_up, opts, bed, CONTACT, seed=seed)]
    original = kernel.advance

    def without_torque(*args, **kwargs):
        assert kwargs.pop("fluid_torque") == FLUID_TORQUE_CODES["none"]
        return original(*args, **kwargs)

    monkeypatch.setattr(kernel, "advance", without_torque)
    runs.append(run.simulate(ST, SH, hold_up, opts, bed, CONTACT, seed=seed))
    monkeypatch.undo()
    a, b = runs
    for part in ("scalars", "profiles", "jumps", "bounces"):
        for name, value in a[part].items():
            np.testing.assert_array_equal(np.asarray(value), np.asarray(b[part][name]),
                                          err_msg=f"{part}.{name}")
    np.testing.assert_array_equal(a["series"], b["series"])
    assert {k: v for k, v in a["meta"].items() if k != "wall_time"} == \
        {k: v for k, v in b["meta"].items() if k != "wall_time"}
    return a


def test_fluid_torque_none_is_bit_identical_to_the_kernel_without_it(monkeypatch, bed):
    opts = _short_options(averaging_time=100.0, max_time=300.0, fluid_torque="none")
    a = _none_is_the_kernel_without_the_argument(monkeypatch, bed, opts, 4e-3, 9)
    assert a["bounces"]["time"].size > 5
    # the uniform mode too (a tiny run)
    opts = _short_options(domain_length=128.0, averaging_time=25.0, max_time=75.0,
                          transient_min=0.0, steady_window=25.0, mode="uniform",
                          steps_per_contact=10, fluid_torque="none")
    _none_is_the_kernel_without_the_argument(monkeypatch, bed, opts, 1.2e-2, 5)


def test_fluid_torque_changes_the_run_and_is_checked(bed):
    opts = _short_options(averaging_time=100.0, max_time=300.0)
    with pytest.raises(run.DCError, match="fluid_torque"):
        run.simulate(ST, SH, 4e-3, _short_options(fluid_torque="magnus"), bed, CONTACT, seed=1)
    none = run.simulate(ST, SH, 4e-3, opts, bed, CONTACT, seed=9)
    stokes = run.simulate(ST, SH, 4e-3, _short_options(averaging_time=100.0, max_time=300.0,
                                                       fluid_torque="stokes"), bed, CONTACT, seed=9)
    assert stokes["scalars"]["flux"] != none["scalars"]["flux"]
    assert stokes["options"]["fluid_torque"] == "stokes"


@pytest.mark.parametrize("bed_variant, expected", [("inherit", "random"), ("regular", "regular"),
                                                   ("random", "random")])
def test_the_dc_bed_is_the_bed_sections_unless_dc_bed_variant_overrides_it(bed_variant, expected):
    """stages.dc_bed: dc.bed_variant replaces the bed section's variant, its count,
    polydispersity and seed kept (the diameters of make_bed with them)."""
    section = {"bed": {"variant": "random", "count": 12, "polydispersity": 0.2, "seed": 3},
               "dc": {"bed_variant": bed_variant}}
    the_bed = stages.dc_bed(section)
    assert the_bed.variant == expected
    reference = make_bed(expected, 12, 0.2, 3)
    np.testing.assert_array_equal(the_bed.radius, reference.radius)
    if expected == "regular":
        np.testing.assert_array_equal(the_bed.radius, np.full(12, 0.5))
    else:
        assert np.ptp(2 * the_bed.radius) > 0 and np.all(np.abs(2 * the_bed.radius - 1) <= 0.2)


def test_every_fluid_torque_name_has_one_kernel_code():
    """The names live in params (what a config may say), the codes beside the kernel."""
    from saltpipe.params import FLUID_TORQUES

    assert set(FLUID_TORQUE_CODES) == set(FLUID_TORQUES)
    assert len(set(FLUID_TORQUE_CODES.values())) == len(FLUID_TORQUES)


def test_the_kernels_interface_is_a_few_structured_values():
    """kernel.advance takes its state as named tuples (Particles, BedRow, FluidState, Records,
    Controls, PairState), at most 12 parameters; every field run.State has is one the
    kernel's tuples take, or one the driver keeps (times, blocks, the collision arrays'
    PairState)."""
    import inspect

    assert len(inspect.signature(kernel.advance.py_func).parameters) <= 12
    fields = set()
    for kind in (kernel.Particles, kernel.FluidState, kernel.Records):
        fields |= set(kind._fields)
    driver = {"series", "blocks", "counters", "collision_log", "n_collisions",
              "collision_counters", "collision_partner"}
    assert set(run.STATE_ARRAYS) - driver <= fields


def test_the_time_series_columns_are_named_once():
    """The kernel's series columns (layout.SERIES_COLUMNS) are the netCDF variables io
    writes, column by column: checked on a short run against the kernel's own array."""
    from saltpipe.dc import layout
    from saltpipe.dem.bed import make_bed

    opts = run.DCOptions(domain_length=32.0, averaging_time=2.0, max_time=6.0, transient_min=2.0,
                     steady_window=1.0, block_time=1.0, checkpoint_interval=2.0,
                     progress_interval=1e9)
    out = run.simulate(ST, SH, 2e-2, opts, make_bed("regular", 16), CONTACT, seed=1)
    ds = io.dc_run_dataset(out, {})
    assert out["series"].shape[1] == layout.N_SERIES == len(layout.SERIES_COLUMNS)
    for k, name in enumerate(layout.SERIES_COLUMNS):
        np.testing.assert_array_equal(ds[name].values, out["series"][:, k])


def test_a_result_is_one_frozen_value_with_one_name_per_quantity(short_run):
    """run.simulate returns a DCResult: frozen, its tables read-only, its jump records named
    as their netCDF variables after per_jump_ (the window mean of per_jump_height is the
    scalar jump_height, computed here afresh), built without touching the run's state."""
    import dataclasses

    from saltpipe.dc.results import DCResult

    assert isinstance(short_run, DCResult) and short_run.flow == Flow(ST, SH)
    with pytest.raises(dataclasses.FrozenInstanceError):
        short_run.scalars = {}
    with pytest.raises(TypeError):
        short_run.jumps["height"] = None
    assert short_run["scalars"] is short_run.scalars       # the mapping access of before
    assert math.isclose(short_run.scalars["jump_height"], short_run.jumps["height"].mean(),
                        rel_tol=1e-12)
    ds = io.dc_run_dataset(short_run, {})
    for name, values in short_run.jumps.items():
        np.testing.assert_array_equal(ds["per_jump_" + name].values, values)
    for name, values in short_run.bounces.items():
        np.testing.assert_array_equal(ds["per_bounce_" + name].values, values)


def test_results_leave_the_state_as_it_is():
    from saltpipe.dc.results import results
    from saltpipe.dem.bed import make_bed

    opts = run.DCOptions(domain_length=32.0, averaging_time=2.0, max_time=6.0, transient_min=2.0,
                         steady_window=1.0, block_time=1.0, checkpoint_interval=2.0,
                         progress_interval=1e9)
    the_bed, last = make_bed("regular", 16), {}
    run.simulate(ST, SH, 2e-2, opts, the_bed, CONTACT, seed=1, on_chunk=lambda s: last.update(s=s))
    state = last["s"]
    before = run.state_arrays(state)
    copies = {k: np.copy(v) for k, v in before.items()}
    results(state, Flow(ST, SH), 2e-2, opts, 1, 1e-3, 32.0, CONTACT)
    after = run.state_arrays(state)
    for name, value in copies.items():
        np.testing.assert_array_equal(after[name], value, err_msg=name)
