"""The DC time loop (numba): particles over the rigid bumpy bed, coupled to the fluid.

(Over 500 lines: the @njit kernels of one time loop and their private helpers stay in one
module, because numba's cache does not notice an edited callee in another module:
docs/numerics.md.)

Time is cut into fluid intervals of length dt_fluid. At the start of each interval the
particles' moments are taken, time-averaged and the fluid profile is solved (fluid.py);
the profile is then frozen while every particle is advanced to the end of the interval:

- multi-rate mode (the default): free flight in closed form (flight.py) in steps of at
  most flight_step, ended at the apex; near the bed (centre below the bed's reach) the
  first touch of a bed sphere is located exactly (a quartic from the local second-order
  expansion of the flight, then Newton on the closed form); contacts are integrated by the
  DEM contact phase of the impact shots (dem/bounce.contact_phase: velocity Verlet, every
  contact start and end landed on), with the drag included;
- uniform mode (the reference): a plain velocity-Verlet loop, what a general DEM code does:
  every particle, in flight or not, advances with the fine contact step dt under the same
  forces (gravity, drag in the frozen profile, a contact check every step against the four
  bed spheres around it, skipped above the bed's reach; contacts switch on at the first
  step that finds an overlap), with the same fluid and the same fluid interval.

Particles do not collide with each other (the paper's choice; dc.collisions = none):
nothing searches for particle pairs. With dc.collisions = binary (multi-rate mode), the
particles in a single flight piece over an interval are searched for pairs that touch and
their contacts integrated (collisions.py, _advance_colliding); the kernel then takes the
collision arrays, and without them numba prunes that branch. Bed spheres come from
dem/bed.py, addressed by unwrapped index.

Fluid torque (fluid_torque = FLUID_TORQUE_STOKES, config dc.fluid_torque = stokes; the
paper's eq. 2.13 has none, the default): the spin relaxes towards half the fluid vorticity,
dw/dt = -(10/3) C_D (w + U'/2) (dem/bounce.py). In the multi-rate flight it is exact in the
step's linear profile (flight.spin, slope g of the step); in contact phases and in the
uniform mode it is one more term of the angular acceleration, with the slope of the frozen
profile at the phase's start (multi-rate) or at the particle (uniform). Its reaction on the
fluid is neglected. With FLUID_TORQUE_NONE no torque term is evaluated (a branch).

Jump bookkeeping (both modes, one set of event handlers): a bounce runs from the first
touch after an apex to the first apex after a separation (contacts in between belong to
it); its rebound is the state at its last separation. A jump runs from a bounce's rebound
to the next first touch: H = apex height - take-off height (centres), L = landing x -
take-off x, t_f its duration.

Resting particles: a particle in contact with at least two bed spheres, slower than
freeze_speed, whose drag cannot roll it out of its pocket (C_D U(z_p) < tan(alpha) for the
steepest downstream contact, alpha the angle of its normal from the vertical: the static
balance of gravity, drag and the downstream contact) is frozen: it stays put, still feels
(and exerts) drag, and costs no contact steps. At every fluid update it is released if the
drag has become large enough to roll it out.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..dem.bounce import (_MAX_ACTIVE, FLUID_TORQUE_NONE, NO_SPHERE, SPIN_RATE_PER_DRAG,
                          STATUS_OK, STATUS_STEP_LIMIT, _centre, _left_index, contact_phase)
from ..dem.contact import pair_force
from . import collisions, fluid, flight

FLIGHT, CONTACT, FROZEN, STALLED = 0, 1, 2, 3
MULTIRATE, UNIFORM = 0, 1

# book columns (per particle, float)
B_T0, B_X0, B_Y0, B_VX0, B_VY0, B_W0 = 0, 1, 2, 3, 4, 5      # take-off of the current jump
B_APEX = 6                                                  # apex height of the jump
B_IVX, B_IVY, B_IW = 7, 8, 9                                # first touch of the bounce
B_TS, B_XS, B_YS, B_VXS, B_VYS, B_WS = 10, 11, 12, 13, 14, 15  # last separation
B_OVERLAP = 16                                              # the bounce's largest overlap / d
N_BOOK = 17
# flag columns (per particle, int)
F_JUMP, F_PAST_APEX, F_BOUNCE = 0, 1, 2
N_FLAGS = 3
# jump record columns
J_T_END, J_PARTICLE, J_RVX, J_RVY, J_RW, J_IVX, J_IVY, J_IW, J_H, J_L, J_TF, J_R = range(12)
N_JUMP = 12
# bounce record columns (K_OVERLAP: the largest overlap of the bounce's contacts over d)
K_T, K_PARTICLE, K_IVX, K_IVY, K_IW, K_RVX, K_RVY, K_RW, K_R, K_OVERLAP = range(10)
N_BOUNCE = 10
# counters
C_CONTACT_STEPS, C_FLIGHT_STEPS, C_FINE_STEPS, C_TOUCHES, C_FLUID, C_DROPPED, C_FREEZE, \
    C_RELEASE, C_STEP_LIMIT, C_ABOVE_GRID, C_STALLS, C_STALL_CYCLES, C_STALL_BUDGET, \
    C_STALL_NONFINITE, C_STALL_SPEED = range(15)
N_COUNTERS = 15
#: the guards that take a particle out of the run (phase STALLED, at rest; counted in
#: C_STALLS and in the guard's own counter): more flight/contact cycles than max_cycles
#: (dc.stall_max_cycles) in one fluid interval; more contact steps than step_budget fluid
#: intervals' worth (dc.stall_step_budget) in one fluid interval; a non-finite state; a
#: horizontal speed of speed_bound or more: SPEED_BOUND, or twice the undisturbed flow's
#: speed at the top of the fluid grid, St Sh grid_height, where that is larger (advance:
#: particles can move no faster than the fluid, which is never faster than that)
GUARD_CYCLES, GUARD_BUDGET, GUARD_NONFINITE, GUARD_SPEED = 1, 2, 3, 4
GUARD_COUNTERS = {GUARD_CYCLES: C_STALL_CYCLES, GUARD_BUDGET: C_STALL_BUDGET,
                  GUARD_NONFINITE: C_STALL_NONFINITE, GUARD_SPEED: C_STALL_SPEED}
SPEED_BOUND = 1e5
#: what the touch search returns for a flight whose state is not finite (its "no touch"
#: is NO_SPHERE; every other integer is a bed sphere's unwrapped index)
NON_FINITE_FLIGHT = NO_SPHERE + 1
#: the run's audit (float, whole run): the largest overlap of a bed contact over the
#: particle's diameter and of a pair contact over the sum of the radii; the highest centre
#: above the fluid origin at a fluid update; the first stall: its time, particle, guard
#: (GUARD_*; 0: none), the impact speed and the overlap / d of the bounce it stalled in, and
#: the particle's speed then
X_BED_OVERLAP, X_PAIR_OVERLAP, X_TOP, X_STALL_T, X_STALL_P, X_STALL_GUARD, \
    X_STALL_IMPACT_SPEED, X_STALL_OVERLAP, X_STALL_SPEED = range(9)
N_AUDIT = 9
# accumulators (sums over time, volume-weighted, of the averaging window)
A_TIME, A_DRAG, A_CONTACT, A_S0, A_FLUX, A_MOVING = range(6)
N_ACC = 6
VOL_ROW, B_ROW = fluid.VOL, fluid.B


@njit(cache=True)
def _emit_jump(jumps, n_jumps, counters, row):
    i = n_jumps[0]
    if i >= jumps.shape[0]:
        counters[C_DROPPED] += 1
        return
    for c in range(N_JUMP):
        jumps[i, c] = row[c]
    n_jumps[0] = i + 1


@njit(cache=True)
def _on_touch(p, t, x, y, vx, vy, w, r, book, flags, jumps, n_jumps, counters, recording):
    """First touch of a bed sphere: ends the current jump if an apex came since the last
    separation (then a new bounce begins, with this impact)."""
    if flags[p, F_PAST_APEX] == 0:
        return
    if flags[p, F_JUMP] == 1 and recording:
        row = np.empty(N_JUMP)
        row[J_T_END], row[J_PARTICLE] = t, p
        row[J_RVX], row[J_RVY], row[J_RW] = book[p, B_VX0], book[p, B_VY0], book[p, B_W0]
        row[J_IVX], row[J_IVY], row[J_IW] = vx, vy, w
        row[J_H] = book[p, B_APEX] - book[p, B_Y0]
        row[J_L] = x - book[p, B_X0]
        row[J_TF] = t - book[p, B_T0]
        row[J_R] = r
        _emit_jump(jumps, n_jumps, counters, row)
    flags[p, F_JUMP] = 0
    flags[p, F_PAST_APEX] = 0
    flags[p, F_BOUNCE] = 1
    book[p, B_IVX], book[p, B_IVY], book[p, B_IW] = vx, vy, w
    book[p, B_OVERLAP] = 0.0


@njit(cache=True)
def _on_separation(p, t, x, y, vx, vy, w, book):
    book[p, B_TS], book[p, B_XS], book[p, B_YS] = t, x, y
    book[p, B_VXS], book[p, B_VYS], book[p, B_WS] = vx, vy, w


@njit(cache=True)
def _on_apex(p, t, y, r, book, flags, bounces, n_bounces, counters, recording):
    """Apex of a flight: the first after a separation completes the bounce (its rebound is
    the last separation) and starts a jump from there."""
    if flags[p, F_PAST_APEX] == 1:
        book[p, B_APEX] = max(book[p, B_APEX], y)
        return
    flags[p, F_PAST_APEX] = 1
    if flags[p, F_BOUNCE] == 1:
        if recording:
            i = n_bounces[0]
            if i < bounces.shape[0]:
                bounces[i, K_T], bounces[i, K_PARTICLE] = book[p, B_TS], p
                bounces[i, K_IVX], bounces[i, K_IVY] = book[p, B_IVX], book[p, B_IVY]
                bounces[i, K_IW] = book[p, B_IW]
                bounces[i, K_RVX], bounces[i, K_RVY] = book[p, B_VXS], book[p, B_VYS]
                bounces[i, K_RW], bounces[i, K_R] = book[p, B_WS], r
                bounces[i, K_OVERLAP] = book[p, B_OVERLAP]
                n_bounces[0] = i + 1
            else:
                counters[C_DROPPED] += 1
        flags[p, F_BOUNCE] = 0
        flags[p, F_JUMP] = 1
        for c in range(6):
            book[p, B_T0 + c] = book[p, B_TS + c]
    book[p, B_APEX] = y


@njit(cache=True)
def _contact_overlap(p, overlap, r, book, audit):
    """A bed contact's overlap (d) in the particle's bounce and the run's audit, over d."""
    ratio = overlap / (2.0 * r)
    if ratio > book[p, B_OVERLAP]:
        book[p, B_OVERLAP] = ratio
    if ratio > audit[X_BED_OVERLAP]:
        audit[X_BED_OVERLAP] = ratio


@njit(cache=True)
def _stall(p, guard, t, vx, vy, book, counters, audit):
    """Take count of particle p stalled by `guard` (GUARD_*) at t, velocity (vx, vy): the
    caller puts it at rest, phase STALLED. The first stall of the run is recorded with the
    impact speed and the overlap of the bounce it stalled in."""
    counters[C_STALLS] += 1
    if guard == GUARD_CYCLES:
        counters[C_STALL_CYCLES] += 1
    elif guard == GUARD_BUDGET:
        counters[C_STALL_BUDGET] += 1
    elif guard == GUARD_NONFINITE:
        counters[C_STALL_NONFINITE] += 1
    else:
        counters[C_STALL_SPEED] += 1
    if audit[X_STALL_GUARD] == 0.0:
        audit[X_STALL_T], audit[X_STALL_P], audit[X_STALL_GUARD] = t, p, guard
        audit[X_STALL_IMPACT_SPEED] = math.hypot(book[p, B_IVX], book[p, B_IVY])
        audit[X_STALL_OVERLAP] = book[p, B_OVERLAP]
        audit[X_STALL_SPEED] = math.hypot(vx, vy)


@njit(cache=True)
def _flight_derivatives(y, vx, vy, c, u0):
    return c * (u0 - vx), -1.0 - c * vy


@njit(cache=True)
def _poly_roots(coeffs):
    """np.roots, guarded: leading coefficients negligible against the largest are dropped
    (a sphere falling at its terminal velocity has no t^4 term), and non-finite
    coefficients give no roots (LAPACK's eigenvalue iteration may not return on them)."""
    scale = 0.0
    for c in coeffs:
        if not math.isfinite(c):
            return np.empty(0, dtype=np.complex128)
        scale = max(scale, abs(c))
    if scale == 0.0:
        return np.empty(0, dtype=np.complex128)
    first = 0
    while first < coeffs.shape[0] - 1 and abs(coeffs[first]) <= 1e-13 * scale:
        first += 1
    if first >= coeffs.shape[0] - 1:
        return np.empty(0, dtype=np.complex128)
    return np.roots((coeffs[first:] / scale).astype(np.complex128))


@njit(cache=True)
def _touch_time(x, y, vx, vy, c, u0, g, cx, cy, reach, t_a, t_b):
    """Earliest entering touch of the circle (cx, cy, reach) by the closed-form flight
    within [t_a, t_b] (times from the state (x, y, vx, vy)); -1 if none.

    Candidates are the roots of the quartic of the second-order expansion of the flight
    about t_a, each polished by Newton on the exact closed form."""
    xa, ya, vxa, vya = flight.state(t_a, x, y, vx, vy, c, u0, g)
    ua = u0 + g * (ya - y)
    ax, ay = _flight_derivatives(ya, vxa, vya, c, ua)
    X, Y = xa - cx, ya - cy
    coeffs = np.array([0.25 * (ax * ax + ay * ay), ax * vxa + ay * vya,
                       vxa * vxa + vya * vya + ax * X + ay * Y, 2.0 * (X * vxa + Y * vya),
                       X * X + Y * Y - reach * reach])
    roots = _poly_roots(coeffs)
    span = t_b - t_a
    best = -1.0
    for z in roots:
        s = z.real
        if abs(z.imag) > 1e-6 * (span + abs(s)) + 1e-9:
            continue
        if s < -1e-9 * (span + 1.0) or s > span * (1.0 + 1e-9) + 1e-12:
            continue
        t = t_a + max(s, 0.0)
        # converged when the step or the residual reaches round-off (a slow particle has a
        # small df, so its last steps are round-off of f / df, far above 1e-14 t)
        ok = False
        for _ in range(12):
            px, py, pvx, pvy = flight.state(t, x, y, vx, vy, c, u0, g)
            dx, dy = px - cx, py - cy
            f = dx * dx + dy * dy - reach * reach
            df = 2.0 * (dx * pvx + dy * pvy)
            if abs(f) <= 1e-13 * reach * reach:
                ok = True
                break
            if df == 0.0:
                break
            step = f / df
            t -= step
            if abs(step) <= 1e-13 * (1.0 + abs(t)):
                ok = True
                break
        if not ok:
            continue
        px, py, pvx, pvy = flight.state(t, x, y, vx, vy, c, u0, g)
        entering = (px - cx) * pvx + (py - cy) * pvy < 0.0
        if entering and t_a - 1e-12 <= t <= t_b + 1e-12 and (best < 0.0 or t < best):
            best = t
    return best


@njit(cache=True)
def _bisect_touch(x, y, vx, vy, c, u0, g, cx, cy, reach, t_a, t_b):
    """Touch time by bisection when the end of [t_a, t_b] overlaps and its start does not."""
    lo, hi = t_a, t_b
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        px, py, _, _ = flight.state(mid, x, y, vx, vy, c, u0, g)
        if (px - cx) ** 2 + (py - cy) ** 2 < reach * reach:
            hi = mid
        else:
            lo = mid
    return lo


#: a touch search window spans at most this distance of travel (in d): the second-order
#: expansion behind the quartic is then accurate to ~1e-6 d and few bed spheres are candidates
_SEARCH_TRAVEL = 0.25


@njit(cache=True)
def _touch_in(x, y, vx, vy, c, u0, g, s0, s1, r, bx, by, br, period):
    """First touch within [s0, s1] over the nearby bed spheres: (t, u) or (-1, NO_SPHERE);
    (-1, NON_FINITE_FLIGHT) for a flight whose state is not finite there."""
    xa, ya, _, _ = flight.state(s0, x, y, vx, vy, c, u0, g)
    xb, yb, _, _ = flight.state(s1, x, y, vx, vy, c, u0, g)
    if not (math.isfinite(xa) and math.isfinite(xb) and abs(xb - xa) < 64.0):
        return -1.0, NON_FINITE_FLIGHT   # (a non-finite or runaway state: the caller stalls it)
    lo = _left_index(min(xa, xb) - r - 0.6, bx, period) - 1
    hi = _left_index(max(xa, xb) + r + 0.6, bx, period) + 1
    # the second-order expansion of the flight about s0 that _touch_time's quartic is
    # built on, P(s) = Pa + V s + A s^2 / 2: over [0, span] it stays within A span^2 / 8 of
    # its chord, so a sphere farther than that (with a margin) from the chord has no root
    # there, and the safety net below needs the exact end inside: neither can find a
    # touch, and the sphere is skipped (the same result, without the quartic's roots)
    _, _, vxa, vya = flight.state(s0, x, y, vx, vy, c, u0, g)
    axa, aya = _flight_derivatives(ya, vxa, vya, c, u0 + g * (ya - y))
    span = s1 - s0
    ex = xa + vxa * span + 0.5 * axa * span * span
    ey = ya + vya * span + 0.5 * aya * span * span
    bend = 0.125 * math.hypot(axa, aya) * span * span
    chord2 = (ex - xa) ** 2 + (ey - ya) ** 2
    # (the quartic's roots are accepted a little outside [0, span]: the margin covers it)
    slack = 1e-6 + 1e-8 * (span + 1.0) * math.hypot(vxa, vya)
    best_t, best_u = -1.0, NO_SPHERE
    for u in range(lo, hi + 1):
        cx, cy, j = _centre(u, bx, by, period)
        reach = r + br[j]
        if (xb - cx) ** 2 + (yb - cy) ** 2 >= reach * reach:
            # distance from the centre to the chord [Pa, P(span)]
            lam = 0.0
            if chord2 > 0.0:
                lam = min(1.0, max(0.0, ((cx - xa) * (ex - xa) + (cy - ya) * (ey - ya)) / chord2))
            dist = math.hypot(xa + lam * (ex - xa) - cx, ya + lam * (ey - ya) - cy)
            if dist - bend > reach * (1.0 + 1e-3) + slack:
                continue
            # moving away all through the window (typically the sphere just left): f(s) =
            # |P(s) - C|^2 - reach^2 rises on [0, span] when the lower bound of f'/2 =
            # X.V + s (V.V + X.A) + s^2 (3/2) V.A + s^3 A.A / 2 is positive there, so the
            # quartic has no entering root
            X, Y = xa - cx, ya - cy
            c1 = vxa * vxa + vya * vya + X * axa + Y * aya
            c2 = 1.5 * (vxa * axa + vya * aya)
            if X * vxa + Y * vya + min(0.0, c1) * span + min(0.0, c2) * span * span > slack * reach:
                continue
        t = _touch_time(x, y, vx, vy, c, u0, g, cx, cy, reach, s0, s1)
        if t < 0.0:   # safety net: an overlap at the end that the quartic did not see
            if ((xb - cx) ** 2 + (yb - cy) ** 2 < reach * reach
                    and (xa - cx) ** 2 + (ya - cy) ** 2 >= reach * reach * (1.0 - 1e-12)):
                t = _bisect_touch(x, y, vx, vy, c, u0, g, cx, cy, reach, s0, s1)
        if t >= 0.0 and (best_u == NO_SPHERE or t < best_t):
            best_t, best_u = t, u
    return best_t, best_u


@njit(cache=True)
def _first_touch(x, y, vx, vy, c, u0, g, h, r, bx, by, br, period, y_reach):
    """First touch of a bed sphere by the flight step of length h: (t, u), (-1, NO_SPHERE)
    or (-1, NON_FINITE_FLIGHT) (_touch_in).
    The part of the (monotone) step below the bed's reach is searched in windows of at
    most _SEARCH_TRAVEL of travel, in order."""
    y1, vy1 = flight.vertical(h, y, vy, c)
    if y > y_reach and y1 > y_reach:
        return -1.0, NO_SPHERE
    if y > y_reach:
        t_a, t_b = flight.time_to_height(y, vy, c, y_reach, h), h
    elif y1 > y_reach:
        t_a, t_b = 0.0, flight.time_to_height(y, vy, c, y_reach, h)
    else:
        t_a, t_b = 0.0, h
    s0 = t_a
    for _ in range(1024):   # (a step below the reach never needs more windows than this)
        if not s0 < t_b:
            break
        _, _, pvx, pvy = flight.state(s0, x, y, vx, vy, c, u0, g)
        s1 = min(t_b, s0 + max(_SEARCH_TRAVEL / max(math.hypot(pvx, pvy), 1e-6),
                               1e-12 * (1.0 + s0)))
        if t_b - s1 < 1e-12 * (1.0 + t_b):
            s1 = t_b
        t, u = _touch_in(x, y, vx, vy, c, u0, g, s0, s1, r, bx, by, br, period)
        if u != NO_SPHERE:
            return t, u
        s0 = s1
    return -1.0, NO_SPHERE


@njit(cache=True)
def _pocket_holds(x, y, r, active, n_active, bx, by, period, drag_accel):
    """Static check of a resting particle: the drag (per unit mass, along +x) cannot roll it
    over its steepest downstream contact: drag < tan(alpha) for every downstream contact
    (alpha = angle of the contact normal from the vertical); with no downstream contact
    the pocket does not hold."""
    held = False
    for i in range(n_active):
        cx, cy, _ = _centre(active[i], bx, by, period)
        dx, dy = cx - x, y - cy
        if dx > 0.0 and dy > 0.0:      # contact downstream of the centre, below it
            held = True
            if drag_accel * dy >= dx:  # tan(alpha) = dx / dy
                return False
    return held


@njit(cache=True)
def _bed_neighbours(k, bx, by, br, period, cx, cy, reach, r):
    """The four bed spheres around left index k (k - 1 .. k + 2): centres and contact
    distances r + radius, in cx, cy, reach (the neighbour list of the plain loop)."""
    for i in range(4):
        cx[i], cy[i], j = _centre(k - 1 + i, bx, by, period)
        reach[i] = r + br[j]


@njit(cache=True)
def _bed_contacts(x, y, vx, vy, w, r, mass, cx, cy, reach, law):
    """Force (x, y; gravity included) and torque of the overlapping neighbours (cx, cy,
    reach: _bed_neighbours) on a particle, their number and their largest overlap."""
    fx, fy, torque = 0.0, -mass, 0.0
    n = 0
    overlap = 0.0
    for i in range(4):
        dx, dy = x - cx[i], y - cy[i]
        d2 = dx * dx + dy * dy
        if d2 < reach[i] * reach[i] and n < _MAX_ACTIVE:
            n += 1
            dist = math.hypot(dx, dy)
            nx, ny = dx / dist, dy / dist
            v_t = -vx * ny + vy * nx - r * w
            overlap = max(overlap, reach[i] - dist)
            f_n, f_t = pair_force(reach[i] - dist, vx * nx + vy * ny, v_t, law)
            fx += f_n * nx - f_t * ny
            fy += f_n * ny + f_t * nx
            torque -= r * f_t
    return fx, fy, torque, n, overlap


@njit(cache=True)
def _advance_uniform(p, t, t_end, pos, vel, spin, radius, phase, book, flags,
                     bx, by, br, period, y_reach_bed, law, dt, c_d, U, dz, St, Sh,
                     z0, jumps, n_jumps, bounces, n_bounces, counters, recording, acc_p,
                     audit, fluid_torque=FLUID_TORQUE_NONE):
    """The reference mode: a plain velocity-Verlet loop with the fine step dt from t to
    t_end, what a general DEM code does. Every step: gravity, the drag in the frozen
    profile, and a contact check against the bed spheres around the particle (a neighbour
    list of four, rebuilt when the particle passes a bed sphere's centre; the check is
    skipped above the bed's reach, where no sphere can touch). The force is taken at the
    predicted velocity (the dashpot and the drag depend on it). Contacts switch on at the
    first step that finds an overlap: touches and separations are not located."""
    r = radius[p]
    mass = (2.0 * r) ** 3
    inertia = 0.1 * mass * (2.0 * r) ** 2
    y_reach = y_reach_bed + r
    x, y, vx, vy, w = pos[p, 0], pos[p, 1], vel[p, 0], vel[p, 1], spin[p]
    cx, cy, reach = np.empty(4), np.empty(4), np.empty(4)
    k = _left_index(x, bx, period)
    _bed_neighbours(k, bx, by, br, period, cx, cy, reach, r)
    fx, fy, torque, n_on, _ = (_bed_contacts(x, y, vx, vy, w, r, mass, cx, cy, reach, law)
                               if y < y_reach else (0.0, -mass, 0.0, 0, 0.0))
    u_f, g_f = fluid.velocity(y - z0, U, dz, St, Sh)
    ax, ay, al = fx / mass + c_d * (u_f - vx), fy / mass - c_d * vy, torque / inertia
    cxa = ax - c_d * (u_f - vx)     # the contacts' x acceleration (as written, the same bits
                                    # as the uniform mode's former force routine)
    if fluid_torque != FLUID_TORQUE_NONE:
        al -= SPIN_RATE_PER_DRAG * c_d * (w + 0.5 * g_f)
    steps = 0
    while t < t_end - 1e-12:
        h = min(dt, t_end - t)
        hx, hy, hw = vx + 0.5 * h * ax, vy + 0.5 * h * ay, w + 0.5 * h * al
        x1, y1 = x + h * hx, y + h * hy
        near = y1 < y_reach
        if near and not cx[1] <= x1 < cx[2]:    # passed a bed sphere's centre
            k = _left_index(x1, bx, period)
            _bed_neighbours(k, bx, by, br, period, cx, cy, reach, r)
        # the force at the predicted velocity (the dashpot and the drag depend on it)
        pvx, pvy, pw = vx + h * ax, vy + h * ay, w + h * al
        if near:
            fx, fy, torque, n1, overlap = _bed_contacts(x1, y1, pvx, pvy, pw, r, mass, cx, cy,
                                                        reach, law)
        else:       # (no call: its array arguments would cost more than the step)
            fx, fy, torque, n1, overlap = 0.0, -mass, 0.0, 0, 0.0
        u_f, g_f = fluid.velocity(y1 - z0, U, dz, St, Sh)
        ax1, ay1, al1 = fx / mass + c_d * (u_f - pvx), fy / mass - c_d * pvy, torque / inertia
        cxa1 = ax1 - c_d * (u_f - pvx)
        if fluid_torque != FLUID_TORQUE_NONE:
            al1 -= SPIN_RATE_PER_DRAG * c_d * (pw + 0.5 * g_f)
        vx1, vy1, w1 = hx + 0.5 * h * ax1, hy + 0.5 * h * ay1, hw + 0.5 * h * al1
        acc_p[0] += 0.5 * h * (cxa + cxa1)   # contact impulse per unit mass
        t += h
        steps += 1
        if n_on == 0 and n1 > 0:
            _on_touch(p, t, x1, y1, vx1, vy1, w1, r, book, flags, jumps, n_jumps, counters,
                      recording)
            counters[C_TOUCHES] += 1
        if n1 > 0:
            _contact_overlap(p, overlap, r, book, audit)
        elif n_on > 0 and n1 == 0:
            _on_separation(p, t, x1, y1, vx1, vy1, w1, book)
        elif n_on == 0 and n1 == 0 and vy > 0.0 >= vy1:
            _on_apex(p, t, max(y, y1), r, book, flags, bounces, n_bounces, counters, recording)
        x, y, vx, vy, w = x1, y1, vx1, vy1, w1
        ax, ay, al, cxa, n_on = ax1, ay1, al1, cxa1, n1
    counters[C_FINE_STEPS] += steps
    pos[p, 0], pos[p, 1], vel[p, 0], vel[p, 1], spin[p] = x, y, vx, vy, w
    phase[p] = CONTACT if n_on > 0 else FLIGHT


# inlined: as a call (with an array argument, U) on the collision-free flight path it cost
# 6 % of a multirate run (benchmarks/dc.py: 0.126 against 0.119 ms per t.u. at M = 1.2e-2)
@njit(cache=True, inline="always")
def _single_flight(x, y, vx, vy, h, y_reach, c_d, U, dz, St, Sh, z0, speed_bound):
    """(True, u_a, g) if the flight from (x, y, vx, vy) over h is one closed-form step
    (flight.state with U = u_a + g (y' - y)): it neither reaches its apex nor enters the
    bed's reach (centre height y_reach), and its state is finite; g is the chord of the
    frozen profile between the step's end heights. Else (False, 0, 0)."""
    if y > y_reach and flight.apex_time(vy, c_d) > h:
        y1, _ = flight.vertical(h, y, vy, c_d)
        if (y1 > y_reach and math.isfinite(x) and math.isfinite(y)
                and math.isfinite(vx) and math.isfinite(vy) and abs(vx) < speed_bound):
            u_a, g_a = fluid.velocity(y - z0, U, dz, St, Sh)
            if abs(y1 - y) > 1e-9:
                u_b, _ = fluid.velocity(y1 - z0, U, dz, St, Sh)
                return True, u_a, (u_b - u_a) / (y1 - y)
            return True, u_a, g_a
    return False, 0.0, 0.0


@njit(cache=True)
def _advance_multirate(p, t, t_end, pos, vel, spin, radius, phase, active, n_active, book,
                       flags, bx, by, br, period, y_reach_bed, law, dt,
                       max_steps, flight_step, c_d, U, dz, St, Sh, z0, freeze_speed,
                       jumps, n_jumps, bounces, n_bounces, counters, recording, acc_p,
                       audit, max_cycles, step_budget, speed_bound,
                       fluid_torque=FLUID_TORQUE_NONE):
    """Advance particle p from t to t_end: closed-form flights, event-located touches and
    the DEM contact phase. acc_p[0] accumulates the contact impulse per unit mass (x); the
    contacts' overlaps go to the bounce's book and the audit; a particle past a guard
    (max_cycles cycles, step_budget intervals' worth of contact steps, a non-finite state,
    speed_bound) stalls (_stall)."""
    r = radius[p]
    mass = (2.0 * r) ** 3
    inertia = 0.1 * mass * (2.0 * r) ** 2
    y_reach = y_reach_bed + r
    x, y, vx, vy, w = pos[p, 0], pos[p, 1], vel[p, 0], vel[p, 1], spin[p]
    act = active[p]
    cycles = 0
    budget = step_budget * (t_end - t) / dt + 1000
    used = 0
    while t < t_end - 1e-12:
        cycles += 1
        if cycles > max_cycles or used > budget:
            _stall(p, GUARD_CYCLES if cycles > max_cycles else GUARD_BUDGET, t, vx, vy, book,
                   counters, audit)
            phase[p] = STALLED
            vx, vy, w = 0.0, 0.0, 0.0
            break
        if phase[p] == FROZEN:
            break
        if phase[p] == CONTACT:
            u_c, g_c = fluid.velocity(y - z0, U, dz, St, Sh)
            vx0 = vx
            status, x, y, vx, vy, w, steps, touches, n_act, elapsed, drag_x, overlap = \
                contact_phase(x, y, vx, vy, w, r, mass, inertia, act, n_active[p], bx, by, br,
                              period, law, dt, max_steps, c_d, u_c, g_c, y, t_end - t,
                              fluid_torque)
            _contact_overlap(p, overlap, r, book, audit)
            n_active[p] = n_act
            t += elapsed
            counters[C_CONTACT_STEPS] += steps
            used += steps
            counters[C_TOUCHES] += touches
            acc_p[0] += vx - vx0 - drag_x
            if status == STATUS_OK:
                phase[p] = FLIGHT
                _on_separation(p, t, x, y, vx, vy, w, book)
            elif status == STATUS_STEP_LIMIT:
                counters[C_STEP_LIMIT] += 1
                if steps == 0:
                    break
            else:
                break   # the interval ends in contact
            continue
        # free flight: one closed-form step, ended at the apex
        h = min(flight_step, t_end - t)
        t_apex = flight.apex_time(vy, c_d)
        at_apex = t_apex <= h
        if at_apex:
            h = t_apex
        # a descending step ends where it enters the bed's reach; below the reach (a layer
        # thinner than a diameter, next to the no-slip kink of U at z = 0) the step uses
        # the local slope of U instead of the chord
        below = y <= y_reach
        if not below and vy < 0.0:
            y_h, _ = flight.vertical(h, y, vy, c_d)
            if y_h < y_reach:   # (just past the crossing, so that the next step is below)
                h_in = flight.time_to_height(y, vy, c_d, y_reach, h) + 1e-9
                if h_in < h:
                    h = h_in
                    at_apex = False
        elif below and vy > 0.0:    # leaving the layer: the step ends just above its top
            y_h, _ = flight.vertical(h, y, vy, c_d)
            if y_h > y_reach:
                h_exit = flight.time_to_height(y, vy, c_d, y_reach, h) + 1e-9
                if 2e-9 < h_exit < h:
                    h = h_exit
                    at_apex = False
        z_a = y - z0
        y1, _ = flight.vertical(h, y, vy, c_d)
        u_a, g_a = fluid.velocity(z_a, U, dz, St, Sh)
        if not below and abs(y1 - y) > 1e-9:
            u_b, _ = fluid.velocity(y1 - z0, U, dz, St, Sh)
            g = (u_b - u_a) / (y1 - y)
        else:
            g = g_a
        counters[C_FLIGHT_STEPS] += 1
        t_hit, u_hit = _first_touch(x, y, vx, vy, c_d, u_a, g, h, r, bx, by, br, period,
                                    y_reach)
        finite = (math.isfinite(x) and math.isfinite(y) and math.isfinite(vx)
                  and math.isfinite(vy) and math.isfinite(h))
        if u_hit == NON_FINITE_FLIGHT or not (finite and abs(vx) < speed_bound):
            _stall(p, GUARD_SPEED if finite and u_hit != NON_FINITE_FLIGHT else GUARD_NONFINITE,
                   t, vx, vy, book, counters, audit)
            phase[p] = STALLED
            vx, vy, w = 0.0, 0.0, 0.0
            break
        if u_hit != NO_SPHERE:
            x, y, vx, vy = flight.state(t_hit, x, y, vx, vy, c_d, u_a, g)
            if fluid_torque != FLUID_TORQUE_NONE:
                w = flight.spin(t_hit, w, SPIN_RATE_PER_DRAG * c_d, g)
            t += t_hit
            _on_touch(p, t, x, y, vx, vy, w, r, book, flags, jumps, n_jumps, counters,
                      recording)
            counters[C_TOUCHES] += 1
            act[0] = u_hit
            n_active[p] = 1
            phase[p] = CONTACT
            continue
        x, y, vx, vy = flight.state(h, x, y, vx, vy, c_d, u_a, g)
        if fluid_torque != FLUID_TORQUE_NONE:
            w = flight.spin(h, w, SPIN_RATE_PER_DRAG * c_d, g)
        t += h
        if at_apex:
            vy = 0.0
            _on_apex(p, t, y, r, book, flags, bounces, n_bounces, counters, recording)
    pos[p, 0], pos[p, 1], vel[p, 0], vel[p, 1], spin[p] = x, y, vx, vy, w
    # resting in a pocket: freeze (see the module docstring)
    if (phase[p] == CONTACT and n_active[p] >= 2 and freeze_speed > 0.0
            and math.hypot(vx, vy) + abs(w) * r < freeze_speed):
        u_f, _ = fluid.velocity(y - z0, U, dz, St, Sh)
        if _pocket_holds(x, y, r, act, n_active[p], bx, by, period, c_d * u_f):
            phase[p] = FROZEN
            vel[p, 0], vel[p, 1], spin[p] = 0.0, 0.0, 0.0
            counters[C_FREEZE] += 1


@njit(cache=True)
def _hand_to_bed(p, t, pos, vel, spin, radius, phase, active, n_active, bx, by, br, period,
                 book, flags, jumps, n_jumps, counters, recording):
    """After a pair contact: a sphere that ends it overlapping bed spheres (it came within
    the bed's reach during the contact) enters the bed contact phase with them, as at a
    first touch (there with the overlap it has). Returns whether it did."""
    r = radius[p]
    x, y = pos[p, 0], pos[p, 1]
    k = _left_index(x, bx, period)
    n = 0
    for u in range(k - 1, k + 3):
        cx, cy, j = _centre(u, bx, by, period)
        if (x - cx) ** 2 + (y - cy) ** 2 < (r + br[j]) ** 2 and n < _MAX_ACTIVE:
            active[p, n] = u
            n += 1
    if n == 0:
        return False
    _on_touch(p, t, x, y, vel[p, 0], vel[p, 1], spin[p], r, book, flags, jumps, n_jumps,
              counters, recording)
    counters[C_TOUCHES] += 1
    n_active[p] = n
    phase[p] = CONTACT
    return True


#: what _advance_colliding does with a particle in an interval: nothing (stalled, or frozen
#: and held), a general advance, the closed form of its one piece, or a general advance
#: after its pieces (up to collisions.MAX_PIECES, split at the apex or where it enters the
#: bed's reach) were searched
_DONE, _GENERAL, _PIECE, _PIECES = 0, 1, 2, 3


@njit(cache=True)
def _collide(i, j, ki, kj, s, shift, t, t_end, pieces, pos, vel, spin, radius, phase, active,
             n_active, book, flags, bx, by, br, period, y_reach_bed, law, dt, max_steps, c_d,
             U, dz, St, Sh, z0, jumps, n_jumps, bounces, n_bounces, counters, recording,
             fluid_torque, log, n_log, cc, partner, todo, t_from, impulse, audit):
    """The pair contact of particles i and j, whose pieces ki, kj touch at t + s (s = 0: a
    contact the last interval's end cut, resumed from the particles' states): both advance
    through it (collisions.pair_contact) and leave their pieces; the rest of their interval
    is a general advance from its end. A contact the interval's end cuts leaves them
    partners. A piece after the apex has the apex recorded first."""
    if s > 0.0:
        for q, k in ((i, ki), (j, kj)):
            if k > 0:    # (pieces after the first start at the apex)
                _on_apex(q, t + pieces[q, k, collisions.P_S0], pieces[q, k, collisions.P_Y],
                         radius[q], book, flags, bounces, n_bounces, counters, recording)
    si = _piece_state(i, ki, s, 0.0, pieces, pos, vel, spin, c_d, fluid_torque)
    sj = _piece_state(j, kj, s, shift, pieces, pos, vel, spin, c_d, fluid_torque)
    vy_i, vy_j = si[3], sj[3]
    v_n = _normal_speed(si, sj)
    u_i, g_i = fluid.velocity(si[1] - z0, U, dz, St, Sh)
    u_j, g_j = fluid.velocity(sj[1] - z0, U, dz, St, Sh)
    status, elapsed, steps, imp_i, imp_j, overlap = collisions.pair_contact(
        si, sj, radius[i], radius[j], law, dt,
        collisions.ENDURING_CONTACT_TIMES * collisions.pair_contact_time(radius[i], radius[j], law),
        t_end - t - s, c_d, u_i, g_i,
        u_j, g_j, fluid_torque)
    cc[collisions.CC_STEPS] += steps
    if status == collisions.PAIR_ENDURING:
        cc[collisions.CC_ENDURING] += 1
    t_c = t + s + elapsed
    ratio = overlap / (radius[i] + radius[j])
    if ratio > audit[X_PAIR_OVERLAP]:
        audit[X_PAIR_OVERLAP] = ratio
    if s > 0.0:
        _log_contact(log, n_log, cc, t + s, i, j, 0.5 * (si[1] + sj[1]), v_n, elapsed, ratio)
    else:
        cc[collisions.CC_RESUMED] += 1
    cut = status == collisions.PAIR_TIME_LIMIT
    partner[i], partner[j] = (j, i) if cut else (-1, -1)
    sj[0] -= shift
    _after_contact(i, si, vy_i, imp_i, t_c, pos, vel, spin, radius, phase, active, n_active,
                   book, flags, bx, by, br, period, y_reach_bed, jumps, n_jumps, bounces,
                   n_bounces, counters, recording, cc, todo, t_from, impulse)
    _after_contact(j, sj, vy_j, imp_j, t_c, pos, vel, spin, radius, phase, active, n_active,
                   book, flags, bx, by, br, period, y_reach_bed, jumps, n_jumps, bounces,
                   n_bounces, counters, recording, cc, todo, t_from, impulse)


@njit(cache=True)
def _log_contact(log, n_log, cc, t, i, j, y, v_n, duration, overlap):
    """Count a located contact and log it (collisions.L_* columns; counted as dropped when
    the log is full); overlap: its largest over the sum of the radii."""
    cc[collisions.CC_LOCATED] += 1
    k = n_log[0]
    if k < log.shape[0]:
        log[k, collisions.L_T], log[k, collisions.L_I], log[k, collisions.L_J] = t, i, j
        log[k, collisions.L_Y], log[k, collisions.L_VN], log[k, collisions.L_DURATION] = \
            y, v_n, duration
        log[k, collisions.L_OVERLAP] = overlap
        n_log[0] = k + 1
    else:
        cc[collisions.CC_DROPPED] += 1


@njit(cache=True)
def _count_contacts(n_ev, events, event_pairs, t, pieces, pos, vel, spin, c_d, fluid_torque,
                    log, n_log, cc):
    """dc.collisions = count: the interval's located contacts logged (duration 0) and
    counted, none resolved: the spheres pass through each other."""
    for e in range(n_ev):
        i, j, s = event_pairs[e, 0], event_pairs[e, 1], events[e, 0]
        si = _piece_state(i, event_pairs[e, 2], s, 0.0, pieces, pos, vel, spin, c_d,
                          fluid_torque)
        sj = _piece_state(j, event_pairs[e, 3], s, events[e, 1], pieces, pos, vel, spin, c_d,
                          fluid_torque)
        _log_contact(log, n_log, cc, t + s, i, j, 0.5 * (si[1] + sj[1]), _normal_speed(si, sj),
                     0.0, 0.0)


@njit(cache=True, inline="always")
def _normal_speed(si, sj):
    """The relative velocity of states si, sj (x, y, vx, vy, ...) along the line of
    centres from j to i (< 0: approaching)."""
    dx, dy = si[0] - sj[0], si[1] - sj[1]
    return ((si[2] - sj[2]) * dx + (si[3] - sj[3]) * dy) / math.hypot(dx, dy)


@njit(cache=True)
def _piece_state(q, k, s, shift, pieces, pos, vel, spin, c_d, fluid_torque):
    """(x + shift, y, vx, vy, w) of particle q at time s into the interval: that of its
    piece k, or (s = 0) the state it holds."""
    st = np.empty(5)
    st[0], st[1], st[2], st[3], st[4] = pos[q, 0], pos[q, 1], vel[q, 0], vel[q, 1], spin[q]
    if s > 0.0:
        pc = pieces[q, k]
        ds = s - pc[collisions.P_S0]
        st[0], st[1], st[2], st[3] = flight.state(ds, pc[collisions.P_X], pc[collisions.P_Y],
                                                  pc[collisions.P_VX], pc[collisions.P_VY],
                                                  c_d, pc[collisions.P_U], pc[collisions.P_G])
        if fluid_torque != FLUID_TORQUE_NONE:
            st[4] = flight.spin(ds, pc[collisions.P_W], SPIN_RATE_PER_DRAG * c_d,
                                pc[collisions.P_G])
    st[0] += shift
    return st


@njit(cache=True)
def _after_contact(q, st, vy0, dv, t_c, pos, vel, spin, radius, phase, active, n_active,
                   book, flags, bx, by, br, period, y_reach_bed, jumps, n_jumps, bounces,
                   n_bounces, counters, recording, cc, todo, t_from, impulse):
    """Particle q leaves a pair contact at t_c in state st (rising with vy0 before it,
    pair-force impulse dv): the rest of its interval is a general advance."""
    pos[q, 0], pos[q, 1], vel[q, 0], vel[q, 1], spin[q] = st[0], st[1], st[2], st[3], st[4]
    impulse[q] += dv
    todo[q] = _GENERAL
    t_from[q] = t_c
    if vy0 > 0.0 >= st[3]:    # knocked from rising to falling: the contact was its apex
        _on_apex(q, t_c, st[1], radius[q], book, flags, bounces, n_bounces, counters, recording)
    if st[1] < y_reach_bed + radius[q] and _hand_to_bed(
            q, t_c, pos, vel, spin, radius, phase, active, n_active, bx, by, br, period,
            book, flags, jumps, n_jumps, counters, recording):
        cc[collisions.CC_BED_HANDOFF] += 1


@njit(cache=True)
def _flight_pieces(pc, t, t_end, x, y, vx, vy, w, y_reach, flight_step, c_d, U, dz, St,
                   Sh, z0, fluid_torque):
    """The pieces (into pc, rows of collisions.N_PIECE) of a particle in flight above the
    bed's reach (centre height y_reach) at t, whose interval is not one closed-form step:
    _advance_multirate's flight steps from t (the same operations), up to the apex and from
    there, each ended where it enters the bed's reach, the last one there; at most
    collisions.MAX_PIECES. Returns how many."""
    n = 0
    tt = t
    while tt < t_end - 1e-12 and n < pc.shape[0] and y > y_reach:
        h = min(flight_step, t_end - tt)
        t_apex = flight.apex_time(vy, c_d)
        at_apex = t_apex <= h
        if at_apex:
            h = t_apex
        enters = False
        if vy < 0.0:
            y_h, _ = flight.vertical(h, y, vy, c_d)
            if y_h < y_reach:
                h_in = flight.time_to_height(y, vy, c_d, y_reach, h) + 1e-9
                if h_in < h:
                    h = h_in
                    at_apex = False
                    enters = True
        y1, _ = flight.vertical(h, y, vy, c_d)
        u_a, g_a = fluid.velocity(y - z0, U, dz, St, Sh)
        if abs(y1 - y) > 1e-9:
            u_b, _ = fluid.velocity(y1 - z0, U, dz, St, Sh)
            g = (u_b - u_a) / (y1 - y)
        else:
            g = g_a
        row = pc[n]
        row[collisions.P_X], row[collisions.P_Y] = x, y
        row[collisions.P_VX], row[collisions.P_VY] = vx, vy
        row[collisions.P_U], row[collisions.P_G], row[collisions.P_W] = u_a, g, w
        row[collisions.P_S0], row[collisions.P_S1] = tt - t, tt + h - t
        n += 1
        if enters or y1 <= y_reach:
            break
        x, y, vx, vy = flight.state(h, x, y, vx, vy, c_d, u_a, g)
        if fluid_torque != FLUID_TORQUE_NONE:
            w = flight.spin(h, w, SPIN_RATE_PER_DRAG * c_d, g)
        tt += h
        if at_apex:
            vy = 0.0
    return n


@njit(cache=True, inline="always")
def _set_piece(pieces, p, k, x, y, vx, vy, u, g, w, s0, s1, x1, y1, vx1, vy1):
    """Piece k of particle p (collisions.P_* columns), its end state given."""
    pieces[p, k, collisions.P_X], pieces[p, k, collisions.P_Y] = x, y
    pieces[p, k, collisions.P_VX], pieces[p, k, collisions.P_VY] = vx, vy
    pieces[p, k, collisions.P_U], pieces[p, k, collisions.P_G] = u, g
    pieces[p, k, collisions.P_W] = w
    pieces[p, k, collisions.P_S0], pieces[p, k, collisions.P_S1] = s0, s1
    pieces[p, k, collisions.P_X1], pieces[p, k, collisions.P_Y1] = x1, y1
    pieces[p, k, collisions.P_VX1], pieces[p, k, collisions.P_VY1] = vx1, vy1


@njit(cache=True, inline="always")
def _set_bounds(bounds, p, k, b):
    """bounds[p, k] = b (collisions.flight_bounds' tuple), element by element."""
    bounds[p, k, 0], bounds[p, k, 1], bounds[p, k, 2], bounds[p, k, 3] = b[0], b[1], b[2], b[3]
    bounds[p, k, 4], bounds[p, k, 5], bounds[p, k, 6], bounds[p, k, 7] = b[4], b[5], b[6], b[7]
    bounds[p, k, 8], bounds[p, k, 9] = b[8], b[9]


@njit(cache=True)
def _advance_colliding(t, t_end, dt_fluid, pos, vel, spin, radius, volume, phase, active, n_active,
                       book, flags, bx, by, br, period, y_reach_bed, law, dt, max_steps,
                       flight_step, c_d, U, dz, St, Sh, z0, freeze_speed, jumps, n_jumps,
                       bounces, n_bounces, counters, recording, acc, fluid_torque, domain,
                       log, n_log, cc, partner, order, work, todo, pieces, bounds, n_pieces,
                       pairs, events, event_pairs, scratch, stack, resolve, audit, max_cycles,
                       step_budget, speed_bound):
    """One fluid interval [t, t_end] of the multi-rate mode with binary collisions
    (collisions.py): the particles in flight above the bed's reach at the interval's start
    are cut into pieces of closed-form flight (one over the interval, _single_flight, or,
    split at the apex, up to collisions.MAX_PIECES, the last ended where it enters the
    bed's reach: _flight_pieces); the pairs whose swept extents overlap in x and y are
    searched for a first contact, and the contacts integrated in the order of their times;
    every other particle, and the rest of the interval of those that collided, advance as
    without collisions. With no contact found, every operation is that of advance's
    collision-free loop, in the same order. domain: the period in x of the particles'
    domain; order: the particles sorted by the start of their x-extent at the last interval
    (updated); the rest is scratch: work (n, 7), todo (n,), pieces (n, MAX_PIECES,
    N_PIECE), bounds (n, MAX_PIECES, N_BOUNDS), n_pieces (n,), pairs (cap, 2), events (cap,
    2), event_pairs (cap, 4), scratch (2, N_PIECE), stack (first_contact_in's): a larger
    pairs buffer, when one interval needs it, is allocated for that interval. resolve:
    False for dc.collisions = count (the contacts logged, not resolved: every particle
    moves as without collisions; a pair found overlapping at an interval start, which
    then includes one passing through, is counted as with binary)."""
    n_p = pos.shape[0]
    h = t_end - t
    lo, hi, y_lo, y_hi = work[:, 0], work[:, 1], work[:, 2], work[:, 3]
    t_from, impulse, vx0 = work[:, 4], work[:, 5], work[:, 6]
    for p in range(n_p):
        todo[p] = _GENERAL
        t_from[p] = t
        impulse[p] = 0.0
        vx0[p] = vel[p, 0]
        r = radius[p]
        n_pieces[p] = 0
        if phase[p] == STALLED:
            todo[p] = _DONE
        elif phase[p] == FROZEN:
            u_f, _ = fluid.velocity(pos[p, 1] - z0, U, dz, St, Sh)
            if _pocket_holds(pos[p, 0], pos[p, 1], r, active[p], n_active[p], bx, by, period,
                             c_d * u_f):
                todo[p] = _DONE
            else:
                phase[p] = CONTACT
                counters[C_RELEASE] += 1
        elif phase[p] == FLIGHT and dt_fluid <= flight_step:
            x, y, vx, vy = pos[p, 0], pos[p, 1], vel[p, 0], vel[p, 1]
            single, u_a, g = _single_flight(x, y, vx, vy, h, y_reach_bed + r, c_d, U, dz,
                                            St, Sh, z0, speed_bound)
            if single:
                # (indexed, not through row views: this loop runs for every particle)
                todo[p] = _PIECE
                x1, y1, vx1, vy1 = flight.state(h, x, y, vx, vy, c_d, u_a, g)
                _set_piece(pieces, p, 0, x, y, vx, vy, u_a, g, spin[p], 0.0, h, x1, y1, vx1,
                           vy1)
                _set_bounds(bounds, p, 0, collisions.bounds_of(x, y, vx, vy, u_a, g, y1, vy1, h))
                n_pieces[p] = 1
            elif (math.isfinite(x) and math.isfinite(y) and math.isfinite(vx)
                  and math.isfinite(vy) and abs(vx) < speed_bound):
                n_pieces[p] = _flight_pieces(pieces[p], t, t_end, x, y, vx, vy, spin[p],
                                             y_reach_bed + r, flight_step, c_d, U, dz, St,
                                             Sh, z0, fluid_torque)
                for k in range(n_pieces[p]):
                    row = collisions.end_piece(pieces[p, k], c_d)
                    _set_bounds(bounds, p, k, collisions.flight_bounds(
                        row, row[collisions.P_S1] - row[collisions.P_S0], c_d))
                if n_pieces[p] > 0:
                    todo[p] = _PIECES
        x_lo, x_hi = pos[p, 0] - r, pos[p, 0] + r
        y_lo[p], y_hi[p] = math.inf, -math.inf     # (not searched: pairs with no one)
        if n_pieces[p] > 0:
            x_lo, x_hi = math.inf, -math.inf
            for k in range(n_pieces[p]):
                x_lo, x_hi = min(x_lo, bounds[p, k, 6] - r), max(x_hi, bounds[p, k, 7] + r)
                y_lo[p] = min(y_lo[p], bounds[p, k, 8] - r)
                y_hi[p] = max(y_hi[p], bounds[p, k, 9] + r)
            if not x_hi - x_lo < 0.5 * domain:   # (sweeps half the domain: not searched)
                y_lo[p], y_hi[p] = math.inf, -math.inf
                x_lo, x_hi = pos[p, 0] - r, pos[p, 0] + r
        lo[p] = x_lo - domain * math.floor(x_lo / domain)
        hi[p] = lo[p] + (x_hi - x_lo)
    # contacts the last interval's end cut go on first, from the states they hold
    for p in range(n_p):
        q = partner[p]
        if q > p and (todo[p] == _DONE or todo[q] == _DONE):   # (one was taken out)
            partner[p], partner[q] = -1, -1
        elif q > p:
            _collide(p, q, 0, 0, 0.0, domain * round((pos[p, 0] - pos[q, 0]) / domain), t,
                     t_end, pieces, pos, vel, spin, radius, phase, active, n_active, book,
                     flags, bx, by, br, period, y_reach_bed, law, dt, max_steps, c_d, U, dz,
                     St, Sh, z0, jumps, n_jumps, bounces, n_bounces, counters, recording,
                     fluid_torque, log, n_log, cc, partner, todo, t_from, impulse, audit)
    for p in range(n_p):
        if todo[p] == _GENERAL:     # (a resumed contact took it out of its pieces)
            y_lo[p], y_hi[p] = math.inf, -math.inf
    collisions.sort_order(order, lo)
    count = collisions.candidate_pairs_2d(order, lo, hi, y_lo, y_hi, domain, pairs)
    if count > pairs.shape[0]:
        pairs = np.empty((count, 2), dtype=np.int64)
        events = np.empty((count, 2))
        event_pairs = np.empty((count, 4), dtype=np.int64)
        collisions.candidate_pairs_2d(order, lo, hi, y_lo, y_hi, domain, pairs)
    n_ev = 0
    for k in range(count):
        i, j = pairs[k, 0], pairs[k, 1]
        cc[collisions.CC_PAIRS] += 1
        shift = domain * round((pos[i, 0] - pos[j, 0]) / domain)
        s, ki, kj = collisions.pieces_first_contact(
            pieces[i], n_pieces[i], bounds[i], pieces[j], n_pieces[j], bounds[j], shift,
            radius[i] + radius[j], c_d, scratch, stack)
        if s == 0.0:
            # overlapping already, and no cut contact: they met while one of them was not
            # in a piece; a contact started at that overlap would be violent and wrong, so
            # the pair is left to pass (and counted)
            cc[collisions.CC_MISSED] += 1
        elif s > 0.0:
            events[n_ev, 0], events[n_ev, 1] = s, shift
            event_pairs[n_ev, 0], event_pairs[n_ev, 1] = i, j
            event_pairs[n_ev, 2], event_pairs[n_ev, 3] = ki, kj
            n_ev += 1
        elif s == -2.0:
            cc[collisions.CC_UNRESOLVED] += 1
    if not resolve:
        _count_contacts(n_ev, events, event_pairs, t, pieces, pos, vel, spin, c_d,
                        fluid_torque, log, n_log, cc)
        n_ev = 0
    # contacts in the order of their times; a particle that has collided has left its
    # pieces, and its later contacts in this interval are not searched
    while True:
        best = -1
        for e in range(n_ev):
            i, j = event_pairs[e, 0], event_pairs[e, 1]
            if (todo[i] >= _PIECE and todo[j] >= _PIECE
                    and (best < 0 or events[e, 0] < events[best, 0])):
                best = e
        if best < 0:
            break
        _collide(event_pairs[best, 0], event_pairs[best, 1], event_pairs[best, 2],
                 event_pairs[best, 3], events[best, 0], events[best, 1], t, t_end, pieces,
                 pos, vel, spin, radius, phase, active, n_active, book, flags, bx, by, br,
                 period, y_reach_bed, law, dt, max_steps, c_d, U, dz, St, Sh, z0, jumps,
                 n_jumps, bounces, n_bounces, counters, recording, fluid_torque, log, n_log,
                 cc, partner, todo, t_from, impulse, audit)
    # every particle to the interval's end, in the collision-free loop's order
    acc_p = np.zeros(1)
    for p in range(n_p):
        if todo[p] == _DONE:
            if phase[p] == FROZEN and recording:   # held by the bed against the drag
                u_f, _ = fluid.velocity(pos[p, 1] - z0, U, dz, St, Sh)
                acc[A_DRAG] += volume[p] * c_d * u_f * dt_fluid
                acc[A_CONTACT] -= volume[p] * c_d * u_f * dt_fluid
            continue
        if todo[p] == _PIECE:
            # (its end state: flight.state over h, end_piece)
            counters[C_FLIGHT_STEPS] += 1
            x, y = pieces[p, 0, collisions.P_X1], pieces[p, 0, collisions.P_Y1]
            vx, vy = pieces[p, 0, collisions.P_VX1], pieces[p, 0, collisions.P_VY1]
            if fluid_torque != FLUID_TORQUE_NONE:
                spin[p] = flight.spin(h, spin[p], SPIN_RATE_PER_DRAG * c_d,
                                      pieces[p, 0, collisions.P_G])
            pos[p, 0], pos[p, 1], vel[p, 0], vel[p, 1] = x, y, vx, vy
            if recording:
                acc[A_DRAG] += volume[p] * (vx - vx0[p])
            continue
        acc_p[0] = 0.0
        _advance_multirate(p, t_from[p], t_end, pos, vel, spin, radius, phase, active,
                           n_active, book, flags, bx, by, br, period, y_reach_bed,
                           law, dt, max_steps, flight_step, c_d,
                           U, dz, St, Sh, z0, freeze_speed, jumps, n_jumps, bounces,
                           n_bounces, counters, recording, acc_p, audit, max_cycles,
                           step_budget, speed_bound, fluid_torque)
        if recording:
            acc[A_CONTACT] += volume[p] * acc_p[0]
            acc[A_DRAG] += volume[p] * (vel[p, 0] - vx0[p] - acc_p[0] - impulse[p])


@njit(cache=True)
def advance(n_intervals, k0, dt_fluid, mode, two_way, pos, vel, spin, radius, volume,
            phase, active, n_active, book, flags, bx, by, br, period, y_reach_bed,
            law, dt, max_steps, flight_step, c_d, St, Sh, z0, dz,
            area, U, S, moments, ema_weight, freeze_speed, series, recording,
            profile_sums, acc, jumps, n_jumps, bounces, n_bounces, counters, bed_layer,
            audit, max_cycles, step_budget, fluid_torque=FLUID_TORQUE_NONE,
            collision_log=None, n_collisions=None,
            collision_counters=None, collision_partner=None, collision_resolve=True,
            fluid_skip_empty=None):
    """Advance the system by n_intervals fluid intervals from interval k0 (time k0 dt_fluid:
    every time is an integer multiple of dt_fluid, so chunking does not change a result).

    Per interval: moments of the particles -> time-averaged moments -> fluid solve (if
    two_way, else U stays as given) -> every particle to the interval end -> frozen
    particles released where the drag now rolls them out. series[i] receives
    (t, flux, moving hold-up, s(0), c(0)) at the start of interval i (c(0): the
    concentration of the layer z < bed_layer); when recording, the
    averaging window's sums (profiles, momentum balance) accumulate; audit (N_AUDIT) takes
    the run's largest overlaps, highest particle and first stall (X_*), max_cycles and
    step_budget are the stall guards of _advance_multirate. fluid_torque:
    FLUID_TORQUE_NONE (eq. 2.13, the default) or FLUID_TORQUE_STOKES (module docstring).
    Binary collisions (multi-rate mode; dc.collisions = binary) are on when collision_log
    (rows of collisions.N_LOG), n_collisions (1,), collision_counters (collisions.N_CC)
    and collision_partner (n,: the partner of a contact cut at t, or -1) are given: each
    interval's particles then advance by _advance_colliding, periodic in x over the
    domain's length area (width 1); with collision_resolve False (dc.collisions = count)
    the contacts are located and logged but not resolved. Left out (None), the collision
    branch is pruned when numba compiles: the collision-free kernel is what it was.
    fluid_skip_empty True (dc.fluid_solve = sparse): the fluid is solved by
    fluid.solve_sparse (every call with collisions gives it as a bool, one compiled kernel
    for both; left out, so is its test). With collisions, the call ends
    after the first interval at whose start a particle is above the fluid grid (counted in
    C_ABOVE_GRID: the run has run away, run.runaway).
    Returns the time reached.
    """
    n_p = pos.shape[0]
    n_bins = moments.shape[1]
    speed_bound = max(SPEED_BOUND, 2.0 * St * Sh * n_bins * dz)
    snap = np.zeros((4, n_bins))
    z = np.empty(n_p)
    acc_p = np.zeros(1)
    t = k0 * dt_fluid
    # The bins from m up hold no moments (no particle there now, nor within the moving
    # average): the fluid is solved below bin m only and is linear above (fluid.solve_to);
    # the particles read the profile through its first m + 1 nodes (fluid.velocity
    # extends it linearly above), and the grid above node m is filled when the call ends.
    m = 0
    for k in range(n_bins):
        for row in range(4):
            if moments[row, k] != 0.0:
                m = k + 1
    m = max(m, 1)
    if not two_way:
        m = n_bins
    extent = 0           # the bins of snap that may be nonzero
    slope = St * Sh * dz
    # profile sums above the level m_ref (the largest m of this call) are kept as sums
    # over the intervals, sum dt (U(m) - slope m) and sum dt, and spread over the bins
    # (closed form) when m_ref rises and when the call ends
    m_ref = m
    pend_u, pend_t = 0.0, 0.0
    if collision_log is not None:
        order = np.arange(n_p)
        work = np.empty((n_p, 7))
        todo = np.empty(n_p, dtype=np.int64)
        pieces = np.empty((n_p, collisions.MAX_PIECES, collisions.N_PIECE))
        bounds = np.empty((n_p, collisions.MAX_PIECES, collisions.N_BOUNDS))
        n_pieces = np.empty(n_p, dtype=np.int64)
        cap = 8 * n_p + 64
        pairs = np.empty((cap, 2), dtype=np.int64)
        events = np.empty((cap, 2))
        event_pairs = np.empty((cap, 4), dtype=np.int64)
        scratch = np.empty((2, collisions.N_PIECE))
        stack = np.empty((collisions.MIN_WINDOW_LEVEL + 2, 8))
    for it in range(n_intervals):
        # 1. moments and fluid
        snap[:, :extent] = 0.0
        for p in range(n_p):
            z[p] = pos[p, 1] - z0
            if z[p] > audit[X_TOP]:
                audit[X_TOP] = z[p]
        extent = fluid.deposit(snap, z, vel[:, 0], volume, dz, U[:m + 1], St, Sh)
        if counters[C_FLUID] == 0:
            moments[:, :] = snap
            m_new = extent
        elif ema_weight == 1.0:
            m_new = max(m, extent)
            moments[:, :m_new] = snap[:, :m_new]
            m_new = extent
        else:
            m_new = max(m, extent)
            moments[:, :m_new] = (1.0 - ema_weight) * moments[:, :m_new] + ema_weight * snap[:, :m_new]
        if two_way:
            m = max(m_new, 1)
        counters[C_FLUID] += 1
        if two_way:
            # (fluid_skip_empty left out: this test is pruned when numba compiles)
            if fluid_skip_empty is not None and fluid_skip_empty:
                s0 = fluid.solve_sparse(moments[:, :m], c_d, area, St, Sh, dz, U[:m + 1],
                                        S[:m + 1])
            else:
                s0 = fluid.solve(moments[:, :m], c_d, area, St, Sh, dz, U[:m + 1], S[:m + 1])
        else:
            s0 = 0.0
        flux, moving, low = 0.0, 0.0, 0.0
        for p in range(n_p):
            flux += volume[p] * vel[p, 0]
            if z[p] < bed_layer:
                low += volume[p]
            if phase[p] != FROZEN and phase[p] != STALLED:
                moving += volume[p]
            if z[p] > n_bins * dz:
                counters[C_ABOVE_GRID] += 1
        series[it, 0], series[it, 1] = t, flux / area
        series[it, 2], series[it, 3] = moving / area, s0
        series[it, 4] = low / (area * bed_layer)
        if recording:
            acc[A_TIME] += dt_fluid
            acc[A_S0] += s0 * dt_fluid
            acc[A_FLUX] += flux / area * dt_fluid
            acc[A_MOVING] += moving / area * dt_fluid
            if m > m_ref:    # bins m_ref..m-1 leave the pending sums
                for k in range(m_ref, m):
                    profile_sums[2, k] += pend_u + pend_t * slope * (k + 0.5)
                    profile_sums[3, k] += pend_t * Sh
                m_ref = m
            for k in range(extent):
                profile_sums[0, k] += snap[VOL_ROW, k] * dt_fluid
                profile_sums[1, k] += snap[B_ROW, k] * dt_fluid
            for k in range(m):
                profile_sums[2, k] += 0.5 * (U[k] + U[k + 1]) * dt_fluid
                profile_sums[3, k] += 0.5 * (S[k] + S[k + 1]) * dt_fluid
            u_m = U[m]
            for k in range(m, m_ref):
                profile_sums[2, k] += (u_m + slope * (k + 0.5 - m)) * dt_fluid
                profile_sums[3, k] += Sh * dt_fluid
            pend_u += (u_m - slope * m) * dt_fluid
            pend_t += dt_fluid
        Uv = U[:m + 1]
        # 2. particles
        t_end = (k0 + it + 1) * dt_fluid
        if collision_log is not None:
            _advance_colliding(t, t_end, dt_fluid, pos, vel, spin, radius, volume, phase,
                               active, n_active, book, flags, bx, by, br, period, y_reach_bed,
                               law, dt, max_steps, flight_step, c_d, Uv, dz, St, Sh, z0,
                               freeze_speed, jumps, n_jumps, bounces, n_bounces, counters,
                               recording, acc, fluid_torque, area, collision_log,
                               n_collisions, collision_counters, collision_partner, order,
                               work, todo, pieces, bounds, n_pieces, pairs, events,
                               event_pairs, scratch, stack, collision_resolve, audit,
                               max_cycles, step_budget, speed_bound)
            t = t_end
            if counters[C_ABOVE_GRID] > 0:
                # a particle above the fluid grid: the run has run away (run.runaway), and
                # within a few intervals the fluid solve diverges; the call ends here
                break
            continue
        for p in range(n_p):
            if phase[p] == STALLED:
                continue
            if phase[p] == FROZEN:
                u_f, _ = fluid.velocity(pos[p, 1] - z0, Uv, dz, St, Sh)
                if _pocket_holds(pos[p, 0], pos[p, 1], radius[p], active[p], n_active[p],
                                 bx, by, period, c_d * u_f):
                    if recording:   # held by the bed against the drag
                        acc[A_DRAG] += volume[p] * c_d * u_f * dt_fluid
                        acc[A_CONTACT] -= volume[p] * c_d * u_f * dt_fluid
                    continue
                phase[p] = CONTACT
                counters[C_RELEASE] += 1
            vx0 = vel[p, 0]
            acc_p[0] = 0.0
            if mode == MULTIRATE and phase[p] == FLIGHT and dt_fluid <= flight_step:
                # the common case, here rather than through _advance_multirate (whose call,
                # with its many array arguments, costs more than the step): a flight whose
                # one step of the interval neither reaches the apex nor enters the bed's
                # reach; the same operations as there, so the same result
                h = t_end - t
                x, y, vx, vy = pos[p, 0], pos[p, 1], vel[p, 0], vel[p, 1]
                single, u_a, g = _single_flight(x, y, vx, vy, h, y_reach_bed + radius[p],
                                                c_d, Uv, dz, St, Sh, z0, speed_bound)
                if single:
                    counters[C_FLIGHT_STEPS] += 1
                    x, y, vx, vy = flight.state(h, x, y, vx, vy, c_d, u_a, g)
                    if fluid_torque != FLUID_TORQUE_NONE:
                        spin[p] = flight.spin(h, spin[p], SPIN_RATE_PER_DRAG * c_d, g)
                    pos[p, 0], pos[p, 1], vel[p, 0], vel[p, 1] = x, y, vx, vy
                    if recording:
                        acc[A_DRAG] += volume[p] * (vx - vx0)
                    continue
            if mode == UNIFORM:
                _advance_uniform(p, t, t_end, pos, vel, spin, radius, phase, book, flags,
                                 bx, by, br, period, y_reach_bed, law, dt, c_d, Uv,
                                 dz, St, Sh, z0, jumps, n_jumps, bounces, n_bounces, counters,
                                 recording, acc_p, audit, fluid_torque)
            else:
                _advance_multirate(p, t, t_end, pos, vel, spin, radius, phase, active,
                                   n_active, book, flags, bx, by, br, period, y_reach_bed,
                                   law, dt, max_steps, flight_step, c_d,
                                   Uv, dz, St, Sh, z0, freeze_speed, jumps, n_jumps, bounces,
                                   n_bounces, counters, recording, acc_p, audit, max_cycles,
                                   step_budget, speed_bound, fluid_torque)
            if recording:
                acc[A_CONTACT] += volume[p] * acc_p[0]
                acc[A_DRAG] += volume[p] * (vel[p, 0] - vx0 - acc_p[0])
        t = t_end
    if recording:
        for k in range(m_ref, n_bins):
            profile_sums[2, k] += pend_u + pend_t * slope * (k + 0.5)
            profile_sums[3, k] += pend_t * Sh
    if two_way:
        fluid.fill_above(m, U, S, St, Sh, dz)
    return t

