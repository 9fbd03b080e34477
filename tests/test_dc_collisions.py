"""Binary collisions between DC particles (dc.collisions; issue 17 item 1). Reference values
come from closed forms (the damped oscillator, straight relative paths in uniform flow),
brute-force searches and dense sampling done here, or from the build before the switch
existed; not from the code under test."""
import dataclasses
import hashlib
import math

import numpy as np
import pytest

from saltpipe.dc import collisions, flight, results, run
from saltpipe.dc.status import CONVERGED_STATUSES
from saltpipe.dem.bed import make_bed
from saltpipe.dem.contact import contact_time
from saltpipe.params import ContactLaw, DCError, DCOptions, Flow

import cpu_pins
import dc_twins

CONTACT = ContactLaw(k_n=1e7, gamma_n=181.8, gamma_t=181.8, mu=0.5)
LAW = CONTACT.kernel_array()
C_D = 0.18      # 18 / St at St = 100


def _dt(n_c):
    """The bed contact's step: the contact time of a unit sphere on an immobile one / n_c."""
    return contact_time(CONTACT.k_n, CONTACT.gamma_n, 1.0) / n_c


def _restitution_closed_form(m_eff):
    """e_n of m_eff x'' = -k_n x - gamma_n x' from x = 0, x' = v: the contact ends when x
    returns to 0, half a damped period pi / omega_d later, the velocity then being
    -v exp(-zeta omega_0 pi / omega_d)."""
    omega_0 = math.sqrt(CONTACT.k_n / m_eff)
    zeta = CONTACT.gamma_n / (2.0 * math.sqrt(CONTACT.k_n * m_eff))
    omega_d = omega_0 * math.sqrt(1.0 - zeta**2)
    return math.exp(-zeta * omega_0 * math.pi / omega_d)


def _head_on(r_i, r_j, speed, n_c):
    """Two spheres approaching along x at +-speed, touching: the measured e_n and duration."""
    si = np.array([0.0, 5.0, speed, 0.0, 0.0])
    sj = np.array([r_i + r_j, 5.0, -speed, 0.0, 0.0])
    status, elapsed, _, _, _, _ = collisions.pair_contact(si, sj, r_i, r_j, LAW, _dt(n_c), 1.0,
                                                       1.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert status == collisions.PAIR_SEPARATED
    return -(si[2] - sj[2]) / (2.0 * speed), elapsed


@pytest.mark.parametrize("r_i, r_j", [(0.5, 0.5), (0.55, 0.45)])
def test_head_on_collision_gives_the_closed_form_restitution(r_i, r_j):
    """Equal unit spheres: m_eff = 1/2 and e_n = 0.880 (Table 1); a 0.55/0.45 pair has the
    pair's effective mass m_i m_j / (m_i + m_j) too. Gravity acts on both alike."""
    m_i, m_j = (2 * r_i) ** 3, (2 * r_j) ** 3
    m_eff = m_i * m_j / (m_i + m_j)
    expected = _restitution_closed_form(m_eff)
    if r_i == r_j:
        assert expected == pytest.approx(0.880, abs=5e-4)
    e, elapsed = _head_on(r_i, r_j, 2.0, 400)     # (the error is 4e-4 at n_c = 50: below)
    assert e == pytest.approx(expected, abs=1e-5)
    zeta = CONTACT.gamma_n / (2.0 * math.sqrt(CONTACT.k_n * m_eff))
    assert elapsed == pytest.approx(math.pi / math.sqrt(CONTACT.k_n / m_eff * (1 - zeta**2)),
                                    rel=1e-4)


def test_restitution_converges_at_second_order_in_the_contact_step():
    expected = _restitution_closed_form(0.5)
    errors = [abs(_head_on(0.5, 0.5, 2.0, n_c)[0] - expected) for n_c in (25, 50, 100, 200)]
    orders = [math.log2(a / b) for a, b in zip(errors, errors[1:])]
    assert errors[1] < 1e-3                 # the default n_c = 50
    assert all(1.8 < p < 2.2 for p in orders), (errors, orders)


def _oblique():
    """An oblique collision with spin, unequal spheres, friction sliding and sticking."""
    r_i, r_j = 0.53, 0.46
    R = r_i + r_j
    angle = 0.7
    si = np.array([3.0, 4.0, 6.0, -1.0, 4.0])      # (spins: the contact point slips)
    sj = np.array([3.0 + R * math.cos(angle), 4.0 - R * math.sin(angle), -2.0, 3.0, 9.0])
    return si, sj, r_i, r_j


def test_an_oblique_collision_with_friction_conserves_momentum():
    si, sj, r_i, r_j = _oblique()
    m = np.array([(2 * r_i) ** 3, (2 * r_j) ** 3])
    before = np.array([si.copy(), sj.copy()])
    status, elapsed, steps, imp_i, imp_j, _ = collisions.pair_contact(
        si, sj, r_i, r_j, LAW, _dt(50), 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    after = np.array([si, sj])
    assert status == collisions.PAIR_SEPARATED and steps > 20
    assert abs(after[0, 4] - before[0, 4]) > 1.0      # friction acted on the spins
    scale = np.abs(m * before[:, 2]).sum()
    assert abs((m * after[:, 2]).sum() - (m * before[:, 2]).sum()) < 1e-14 * scale
    # vertically, gravity takes (m_i + m_j) per unit time from the pair
    vy = (m * after[:, 3]).sum() - (m * before[:, 3]).sum() + m.sum() * elapsed
    assert abs(vy) < 1e-14 * scale
    # the pair force's impulses are equal and opposite
    assert m[0] * imp_i == pytest.approx(-m[1] * imp_j, rel=1e-13)
    assert m[0] * imp_i == pytest.approx(m[0] * (after[0, 2] - before[0, 2]), rel=1e-12)


def test_a_collision_far_along_the_domain_is_the_collision_at_its_start():
    """The contact is integrated about i's centre: at x = 5e4 (unwrapped positions grow)
    it ends, like at x = 3, at zero overlap after the same steps (the overlap is resolved
    to round-off of R, not of x)."""
    near = _oblique()
    far = _oblique()
    far[0][0] += 5e4
    far[1][0] += 5e4
    a = collisions.pair_contact(near[0], near[1], near[2], near[3], LAW, _dt(50), 1.0, 1.0,
                                0.0, 0.0, 0.0, 0.0, 0.0)
    b = collisions.pair_contact(far[0], far[1], far[2], far[3], LAW, _dt(50), 1.0, 1.0,
                                0.0, 0.0, 0.0, 0.0, 0.0)
    assert a[0] == b[0] == collisions.PAIR_SEPARATED and a[2] == b[2]
    np.testing.assert_allclose(far[0][2:], near[0][2:], rtol=1e-9)
    np.testing.assert_allclose(far[1][2:], near[1][2:], rtol=1e-9)


def test_an_oblique_collision_conserves_angular_momentum_about_a_fixed_point():
    """L = sum m (x v_y - y v_x) + I w about the origin, in the frame falling freely with
    gravity (velocity Verlet integrates the uniform acceleration exactly, so there y' = y +
    t^2/2 and v_y' = v_y + t): the pair force's moment and the torques at the contact point
    cancel, so L is conserved to round-off."""
    si, sj, r_i, r_j = _oblique()
    m = np.array([(2 * r_i) ** 3, (2 * r_j) ** 3])
    inertia = 0.1 * m * (2 * np.array([r_i, r_j])) ** 2

    def moment(states, t):
        x, y = states[:, 0], states[:, 1] + 0.5 * t * t
        vx, vy = states[:, 2], states[:, 3] + t
        return float((m * (x * vy - y * vx) + inertia * states[:, 4]).sum())

    before = moment(np.array([si.copy(), sj.copy()]), 0.0)
    _, elapsed, _, _, _, _ = collisions.pair_contact(si, sj, r_i, r_j, LAW, _dt(50), 1.0, 1.0,
                                                  0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    after = moment(np.array([si, sj]), elapsed)
    assert abs(after - before) < 1e-13 * (abs(before) + 10.0)


def _piece(x, y, vx, vy, u=0.0, g=0.0, h=0.25, c=C_D):
    """A piece over [0, h] (collisions.P_* columns), its end state set by end_piece."""
    row = np.zeros(collisions.N_PIECE)
    row[:6] = x, y, vx, vy, u, g
    row[collisions.P_S0], row[collisions.P_S1] = 0.0, h
    return collisions.end_piece(row, c)


def _straight_first_contact(pi, pj, R, c):
    """In a uniform flow (g = 0) with the same drag, D(s) = D0 + dV (1 - e^{-cs}) / c: a
    straight relative path; the contact is the first root of |D0 + dV tau| = R."""
    D0 = pi[:2] - pj[:2]
    dV = pi[2:4] - pj[2:4]
    a, b, q = dV @ dV, 2 * D0 @ dV, D0 @ D0 - R * R
    disc = b * b - 4 * a * q
    if disc < 0:
        return -1.0
    tau = (-b - math.sqrt(disc)) / (2 * a)
    if tau < 0 or c * tau >= 1:
        return -1.0
    return -math.log1p(-c * tau) / c


@pytest.mark.parametrize("miss", [-1e-3, -1e-8, 1e-8, 0.3])
def test_first_contact_of_a_grazing_pass_in_uniform_flow(miss):
    """Two pieces that pass at closest distance R + miss in the middle of the interval, far
    apart at both its ends: a graze 1e-8 deep is found at its closed-form time, a miss by
    1e-8 is not."""
    R, h, c = 1.0, 0.25, C_D
    b = R + miss                             # impact parameter of the straight path
    pi = _piece(0.0, 5.0 + b, 20.0, 0.0, u=2.0)
    pj = _piece(0.0, 5.0, 0.0, 0.0, u=2.0)
    # put j where the path's closest point comes at mid-interval
    tau_mid = -math.expm1(-c * h / 2) / c
    pj[0] = 20.0 * tau_mid
    collisions.end_piece(pj, c)
    bi = collisions.flight_bounds(pi, h, c)
    bj = collisions.flight_bounds(pj, h, c)
    A = collisions.bound_pair_acceleration(bi, bj, c)
    s = collisions.first_contact(pi, pj, 0.0, R, h, c, A)
    expected = _straight_first_contact(pi, pj, R, c)
    dx0 = pi[:2] - pj[:2]
    assert dx0 @ dx0 > 4 * R * R                         # apart at the start ...
    xi, yi, _, _ = flight.state(h, *pi[:4], c, pi[4], pi[5])
    xj, yj, _, _ = flight.state(h, *pj[:4], c, pj[4], pj[5])
    assert math.hypot(xi - xj, yi - yj) > 2 * R          # ... and at the end
    if expected < 0:
        assert s == -1.0
    else:
        assert s == pytest.approx(expected, abs=1e-9)
        assert 0.1 < s < 0.125


def _bisected_first_contact(gap, lo, hi):
    """The first contact of a pair by plain bisection of its gap(s) between lo (apart) and
    hi (touching): the independent reference of the contact searches."""
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if gap(mid) <= 0 else (mid, hi)
    return hi


def test_first_contact_in_shear_matches_dense_sampling():
    """Random pieces in a sheared profile (no closed form): the first contact agrees with
    the first sign change of |D|^2 - R^2 on a fine grid, refined by bisection here."""
    rng = np.random.default_rng(4)
    h, c = 0.25, C_D
    found = 0
    for _ in range(300):
        pi = _piece(0.0, rng.uniform(3, 6), rng.uniform(-2, 15), rng.uniform(-6, 6),
                    u=rng.uniform(0, 10), g=rng.uniform(0, 2))
        pj = _piece(rng.uniform(-3, 3), rng.uniform(3, 6), rng.uniform(-2, 15),
                    rng.uniform(-6, 6), u=rng.uniform(0, 10), g=rng.uniform(0, 2))
        R = rng.uniform(0.9, 1.1)
        if any(flight.apex_time(p[3], c) <= h for p in (pi, pj)):
            continue                 # a piece has no apex (the kernel's rule)
        grid = np.linspace(0, h, 2001)     # (steps of 1.25e-4; bisection refines below)

        def gap(s):
            a = flight.state(s, *pi[:4], c, pi[4], pi[5])
            b = flight.state(s, *pj[:4], c, pj[4], pj[5])
            return (a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 - R * R

        f = np.array([gap(s) for s in grid])
        if f[0] <= 0:
            continue
        inside = np.nonzero(f <= 0)[0]
        A = collisions.bound_pair_acceleration(collisions.flight_bounds(pi, h, c),
                                               collisions.flight_bounds(pj, h, c), c)
        s = collisions.first_contact(pi, pj, 0.0, R, h, c, A)
        if inside.size == 0:
            assert s == -1.0 or gap(s) <= 0   # (a graze between grid points may be found)
            continue
        hi = _bisected_first_contact(gap, grid[inside[0] - 1], grid[inside[0]])
        assert s == pytest.approx(hi, abs=1e-10)
        found += 1
    assert found > 20


def test_the_pair_sweep_finds_the_brute_force_pairs_across_the_seam():
    """Random x-extents on a periodic domain, many of them across its end: the sorted sweep
    gives exactly the pairs a brute-force O(N^2) comparison of the circular extents gives."""
    rng = np.random.default_rng(8)
    period = 100.0
    for trial in range(20):
        n = 300
        start = rng.uniform(-3, period + 3, n)          # some beyond either end
        width = rng.uniform(0.5, 4.0, n)
        lo = start - period * np.floor(start / period)
        hi = lo + width
        order = rng.permutation(n)
        collisions.sort_order(order, lo)
        assert np.all(np.diff(lo[order]) >= 0)
        pairs = np.empty((20 * n, 2), dtype=np.int64)
        unbounded_lo, unbounded_hi = np.full(n, -np.inf), np.full(n, np.inf)   # (x alone)
        count = collisions.candidate_pairs_2d(order, lo, hi, unbounded_lo, unbounded_hi,
                                              period, pairs)
        found = {tuple(sorted(p)) for p in pairs[:count]}
        assert len(found) == count                       # each pair once
        brute = set()
        for i in range(n):
            for j in range(i + 1, n):
                gap_ij = (lo[j] - lo[i]) % period        # j starts inside i, or i inside j
                gap_ji = (lo[i] - lo[j]) % period
                if gap_ij <= width[i] or gap_ji <= width[j]:
                    brute.add((i, j))
        assert found == brute
        assert any(hi[i] > period for i, _ in brute)     # pairs across the seam were tested
        # with y-extents too (a tenth not searched: empty extents): those that overlap
        y_lo = rng.uniform(0, 20, n)
        y_hi = y_lo + rng.uniform(0.5, 3.0, n)
        off = rng.random(n) < 0.1
        y_lo[off], y_hi[off] = np.inf, -np.inf
        count = collisions.candidate_pairs_2d(order, lo, hi, y_lo, y_hi, period, pairs)
        found_2d = {tuple(sorted(p)) for p in pairs[:count]}
        assert len(found_2d) == count
        assert found_2d == {(i, j) for i, j in brute
                            if y_lo[i] <= y_hi[j] and y_lo[j] <= y_hi[i]}
        assert 0 < count < len(brute)


def _short_options(**changes):
    base = dict(domain_length=256.0, averaging_time=50.0, max_time=150.0, transient_min=25.0,
                steady_window=25.0, block_time=12.5, checkpoint_interval=50.0,
                progress_interval=1e9)
    base.update(changes)
    return DCOptions(**base)


#: outputs added after the pinned build, left out of the digest: the audit's per-bounce
#: overlap, the contact law in the metadata (the pinned run is not_steady, a status the
#: audit leaves as it is) and the hold-up's deviation from its target (a ratio of two
#: digested scalars, hold_up and hold_up_target)
_ADDED_SINCE_PIN = {"bounces": {"max_overlap"}, "meta": {"wall_time", "k_n", "gamma_n", "gamma_t"},
                    "scalars": {"hold_up_deviation"}}
#: the jump records' names of the pinned build, where they have changed since (sorted by
#: these, as that build's digest was)
_PINNED_NAMES = {"jumps": {"end_time": "time", "height": "jump_height", "length": "jump_length"}}


def _short_run_digest(**changes):
    """SHA-256 over every output array and counter of a short DC run (M = 3.1e-2, 256 d)
    that the build before dc.collisions had (_ADDED_SINCE_PIN left out); the same function,
    run by that build, made the pin below."""
    out = run.simulate(100.0, 0.05, 3.1e-2, _short_options(**changes), make_bed("regular", 64),
                       CONTACT, seed=7)
    digest = hashlib.sha256()
    for part in ("scalars", "profiles", "jumps", "bounces"):
        pinned = _PINNED_NAMES.get(part, {})
        for name in sorted(out[part], key=lambda name: pinned.get(name, name)):
            if name != "collisions" and name not in _ADDED_SINCE_PIN.get(part, ()):
                digest.update(np.ascontiguousarray(out[part][name]).tobytes())
    digest.update(out["series"].tobytes())
    for name in sorted(out["meta"]):
        if name not in _ADDED_SINCE_PIN["meta"]:
            digest.update(repr(out["meta"][name]).encode())
    return digest.hexdigest(), out


#: _short_run_digest() of main at d0b24fb, before dc.collisions, per instruction-set family
#: (tests/cpu_pins.py; regenerate only from a build without the switch: this pins that
#: `none` is that build, bit for bit)
_NONE_DIGESTS = {
    frozenset({"avx2", "avx512f", "fma"}):
        "4498217885f551fa1102fd515dab0c63ac4091c565fbf54d86e2b5647fd90535",
    frozenset({"avx2", "fma"}):
        "7f5ccfb844801e19b91e8541bcce647d78343203c0e8c49f887a31f30c9cb4e7",
}


def test_collisions_none_is_bit_identical_to_the_build_before_the_switch():
    expected = cpu_pins.pinned(_NONE_DIGESTS, "the collision-free run's digest")
    digest, out = _short_run_digest(collisions="none")
    assert digest == expected
    assert "collisions" not in out and "collisions" not in out["jumps"]


#: the collision-free run's means: (the members' mean, its error, one run's error;
#: tests/dc_twins.py), the twin of the digest above, which holds on any CPU. Made by
#: `python benchmarks/regression_reference.py --members 64` at commit 0def2c4 on 2026-12-24,
#: CPU flags [avx2, fma]: 64 members of 9000 time units, false failures 1.7e-4 per quantity.
#: The run's own block errors would understate the scatter of runs by 1.1-1.2 (the bed
#: stress's overstate it by 1 / 0.33); the run as this build makes it on that CPU lies within
#: 1.3 combined errors of each.
_COLLISION_FREE_REFERENCE = {
    "flux": (2.912879063065299, 0.00208, 0.0166),
    "particle_stress_bed": (0.00679370055699385, 4.88e-06, 3.9e-05),
    "jump_height": (74.37462570151858, 0.123, 0.984),
    "jump_length": (2519.9526286993596, 4.61, 36.9),
    "impact_speed": (54.83644251452127, 0.0471, 0.377),
}

#: the settings in which the twin differs from the digest's short run: its lengths of time
_TWIN_LENGTHS = {"transient_min", "steady_window", "averaging_time", "block_time", "max_time",
                 "checkpoint_interval", "progress_interval"}


def test_the_collision_free_run_matches_its_reference_statistically():
    """The digest's run (the same case, hold-up, domain, bed, contact law and seed, and
    every setting but the lengths of time), run for 9000 time units instead of 150: its
    means within K = 4 combined errors of the reference's, on any CPU."""
    twin = dc_twins.TWINS["collision_free"]
    assert (twin.St, twin.Sh, twin.hold_up, twin.seed, twin.bed, twin.contact) == (
        100.0, 0.05, 3.1e-2, 7, ("regular", 64), CONTACT)
    short, long = _short_options(collisions="none"), twin.dc_options()
    other = {f.name for f in dataclasses.fields(DCOptions)
             if getattr(short, f.name) != getattr(long, f.name)}
    assert other <= _TWIN_LENGTHS, other - _TWIN_LENGTHS
    out = twin.simulate()
    assert out["meta"]["status"] in CONVERGED_STATUSES
    bad = dc_twins.differences(out["scalars"], _COLLISION_FREE_REFERENCE)
    assert not bad, ("the collision-free run moved (if on purpose, regenerate with python "
                     "benchmarks/regression_reference.py and say why in the commit): "
                     + "; ".join(bad))


def test_binary_collisions_change_the_run_and_are_counted():
    digest, out = _short_run_digest(collisions="binary")
    assert digest not in _NONE_DIGESTS.values()
    c = out["collisions"]
    assert c["collisions_located"] > 10
    assert out["meta"]["stalls"] == 0
    counts = out["jumps"]["collisions"]
    assert counts.size == out["jumps"]["end_time"].size and counts.max() >= 1
    assert c["collision_jump_fraction"] == pytest.approx((counts > 0).mean())
    # rate per particle and time unit: two particles per collision of the window
    assert 0 < c["collision_rate"] < 1


def test_binary_with_no_contact_is_the_collision_free_run():
    """Where no pair ever touches, every operation is the collision-free loop's: a dilute
    run (two particles, whose extents overlap now and then but which never touch: seed 1;
    M = 2e-3 is nearest the volume of its first two draws, 2.35e-3, rather than of one,
    1.03e-3: dc.run.particle_diameters) gives the same outputs with binary as with none."""
    the_bed = make_bed("regular", 64)
    a = run.simulate(100.0, 0.05, 2e-3, _short_options(domain_length=512.0), the_bed,
                     CONTACT, seed=1)
    b = run.simulate(100.0, 0.05, 2e-3, _short_options(domain_length=512.0, collisions="binary"),
                     the_bed, CONTACT, seed=1)
    assert a["scalars"]["n_particles"] == 2
    assert b["collisions"]["collision_pairs_compared"] > 10
    assert b["collisions"]["collisions_located"] == 0
    assert b["collisions"]["collision_missed_pair_intervals"] == 0
    for part in ("scalars", "profiles", "bounces"):
        for name, value in a[part].items():
            np.testing.assert_array_equal(value, b[part][name], err_msg=f"{part}.{name}")
    np.testing.assert_array_equal(a["series"], b["series"])


def test_count_moves_as_none_and_counts_the_contacts_it_passes_through():
    """dc.collisions = count: every output but the collision counts is the collision-free
    run's, bit for bit (the same short run as the pinned digest, compared here on one
    machine), and the contacts are located (the binary run of the same seed, whose first
    collision comes before any trajectory differs, locates that one at the same time) but
    none is resolved: no pair-contact step, no contact resumed."""
    none_digest, _ = _short_run_digest(collisions="none")
    count_digest, counted = _short_run_digest(collisions="count")
    assert count_digest == none_digest
    c = counted["collisions"]
    assert c["collisions_located"] > 10
    assert c["collision_steps"] == 0 and c["collisions_resumed"] == 0
    assert c["collisions_enduring_cut"] == 0 and c["collision_bed_handoffs"] == 0
    counts = counted["jumps"]["collisions"]
    assert counts.size == counted["jumps"]["end_time"].size and counts.max() >= 1
    assert 0 < c["collision_rate"] < 1

    def first_contact(collisions):
        state = run.initial_state(3.1e-2, Flow(100.0, 0.05), _short_options(collisions=collisions),
                                  make_bed("regular", 64), 7)
        while state.n_collisions[0] == 0 and state.t < 150:
            run.advance_state(state, 4, Flow(100.0, 0.05), _short_options(collisions=collisions),
                              make_bed("regular", 64), CONTACT)
        return state.collision_log[0]

    first_count, first_binary = first_contact("count"), first_contact("binary")
    assert first_count[collisions.L_T] == first_binary[collisions.L_T]
    assert first_count[[collisions.L_I, collisions.L_J]].tolist() == \
        first_binary[[collisions.L_I, collisions.L_J]].tolist()
    assert first_count[collisions.L_DURATION] == 0 < first_binary[collisions.L_DURATION]
    assert first_count[collisions.L_VN] == first_binary[collisions.L_VN] < 0


def test_collisions_per_jump_count_the_jumps_window():
    """Collisions of a jump's particle in (take-off, landing]; each collision counts for
    both its particles."""
    log = np.zeros((4, collisions.N_LOG))
    log[:, collisions.L_T] = [1.0, 2.5, 2.5, 9.0]
    log[:, collisions.L_I] = [0, 0, 1, 2]
    log[:, collisions.L_J] = [1, 2, 2, 0]
    jumps = {"end_time": np.array([3.0, 8.0, 10.0, 3.0]), "flight_time": np.array([2.5, 5.0, 2.0, 1.0]),
             "particle": np.array([0, 0, 0, 2])}
    # particle 0: collisions at 1.0, 2.5, 9.0; particle 2: 2.5 (twice), 9.0
    np.testing.assert_array_equal(results.collisions_per_jump(jumps, log), [2, 0, 1, 2])


@pytest.mark.parametrize("changes, words", [
    (dict(collisions="ternary"), ["dc.collisions", "'ternary'", "none, binary, count"]),
    (dict(collisions="binary", mode="uniform"), ["dc.collisions = binary", "dc.mode = 'uniform'"]),
    (dict(collisions="count", mode="uniform"), ["dc.collisions = count", "dc.mode = 'uniform'"]),
    (dict(collisions="binary", fluid_interval=0.5, flight_step=0.25, block_time=12.5),
     ["dc.collisions = binary", "dc.fluid_interval = 0.5", "dc.flight_step = 0.25"]),
])
def test_bad_collision_settings_fail_clearly(changes, words):
    with pytest.raises(DCError) as err:
        _short_options(**changes).check()
    for word in words:
        assert word in str(err.value)


def test_a_binary_run_writes_its_collision_outputs_with_units(tmp_path):
    from saltpipe import io

    _, out = _short_run_digest(collisions="binary")
    ds = io.dc_run_dataset(out, {})
    assert ds.attrs["collisions"] == "binary"
    _, counted = _short_run_digest(collisions="count")
    assert io.dc_run_dataset(counted, {}).attrs["collisions"] == "count"
    assert ds["per_jump_collisions"].sizes["jump"] == out["jumps"]["end_time"].size
    for name in ("collision_rate", "collision_jump_fraction", "per_jump_collisions",
                 "collisions_located"):
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
    _, none = _short_run_digest(collisions="none")
    plain = io.dc_run_dataset(none, {})
    assert "collisions" not in plain.attrs and "per_jump_collisions" not in plain


def test_a_fast_collision_in_shear_gains_no_energy():
    """Two spheres meeting at a relative speed of ~400 (a sphere at the top of the layer, U
    ~ 500, hitting a slow one) in a shear flow with drag: the contact lasts t_c = pi /
    omega_d of the pair (~35 steps of the bed contact's dt: n_c / sqrt(2) for equal
    spheres), short against the drag time 1 / C_D, so the kinetic energy of the relative
    motion (with the spins' energy) can only fall: e_n < 1 and friction dissipates; the
    drag's work over t_c is bounded here by C_D t_c times the energies."""
    r_i, r_j = 0.5, 0.5
    R = r_i + r_j
    angle = 0.4
    si = np.array([0.0, 100.0, 450.0, -20.0, 0.0])
    sj = np.array([R * math.cos(angle), 100.0 - R * math.sin(angle), 50.0, 30.0, 0.0])
    m, inertia = 1.0, 0.1
    m_eff = 0.5

    def relative_energy(a, b):
        dv = a[2:4] - b[2:4]
        return 0.5 * m_eff * dv @ dv + 0.5 * inertia * (a[4] ** 2 + b[4] ** 2)

    before = relative_energy(si, sj)
    dt = _dt(50)
    status, elapsed, steps, _, _, _ = collisions.pair_contact(
        si, sj, r_i, r_j, LAW, dt, 1.0, 1.0, C_D, 500.0, 5.0, 300.0, 5.0)
    assert status == collisions.PAIR_SEPARATED
    t_c = collisions.pair_contact_time(r_i, r_j, LAW)
    assert t_c == pytest.approx(_dt(1) / math.sqrt(2.0), rel=0.05)
    assert elapsed == pytest.approx(t_c, rel=0.05) and 30 <= steps <= 40
    assert C_D * elapsed < 1e-3
    after = relative_energy(si, sj)
    assert after < before * (1.0 + 2.0 * C_D * elapsed)
    # the normal part keeps e_n^2 of its energy at most (friction takes more)
    assert after < before


def test_a_run_whose_particles_leave_the_fluid_grid_is_flagged_runaway():
    """A grid of 12 d under jumps that reach ~100 d (M = 3.1e-2, 256 d, none): a particle
    rises above it within the first chunk, and the run ends there flagged runaway instead
    of running to max_time."""
    out = run.simulate(100.0, 0.05, 3.1e-2, _short_options(grid_height=12.0), make_bed("regular", 64),
                       CONTACT, seed=7)
    assert run.STATUS_FLAGS[out["meta"]["status"]] == "runaway"
    assert out["meta"]["end_time"] <= 2 * 12.5 + 1e-9
    assert math.isnan(out["scalars"]["flux"])
    normal = run.simulate(100.0, 0.05, 3.1e-2, _short_options(max_time=75.0, averaging_time=25.0),
                          make_bed("regular", 64), CONTACT, seed=7)
    assert run.STATUS_FLAGS[normal["meta"]["status"]] != "runaway"


def _apex_pieces(x, y, vx, vy, u, g, h, c):
    """The two pieces of a flight that reaches its apex within [0, h] (the kernel's split:
    the second starts at the apex with vy = 0, in the profile's chord about its height)."""
    t_apex = flight.apex_time(vy, c)
    assert 0 < t_apex < h
    pcs = np.zeros((collisions.MAX_PIECES, collisions.N_PIECE))
    pcs[0, :6] = x, y, vx, vy, u, g
    pcs[0, collisions.P_S0], pcs[0, collisions.P_S1] = 0.0, t_apex
    xa, ya, vxa, _ = flight.state(t_apex, x, y, vx, vy, c, u, g)
    pcs[1, :6] = xa, ya, vxa, 0.0, u + g * (ya - y), g
    pcs[1, collisions.P_S0], pcs[1, collisions.P_S1] = t_apex, h
    for row in pcs:
        collisions.end_piece(row, c)
    return pcs


def _position(pcs, n, s, c):
    k = 0 if n == 1 or s <= pcs[0, collisions.P_S1] else 1
    p = pcs[k]
    return np.array(flight.state(s - p[collisions.P_S0], *p[:4], c, p[4], p[5])[:2])


def test_a_contact_after_an_apex_within_the_interval_is_found():
    """Sphere i reaches its apex a third into the interval and is hit after it by j (one
    piece): the search over the pieces' windows gives the contact at the first sign change
    of |D|^2 - R^2 along the two-piece flight, found here on a grid and by bisection; and
    it falls in i's second piece."""
    h, c, R = 0.25, C_D, 1.0
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(100):
        vy = rng.uniform(0.03, 0.2)                # apex at ~ vy: inside [0, h]
        if not 0.02 < flight.apex_time(vy, c) < h - 0.02:
            continue
        pi = _apex_pieces(0.0, 10.0, rng.uniform(0, 3), vy, 2.0, 0.3, h, c)
        pj = np.zeros((collisions.MAX_PIECES, collisions.N_PIECE))
        pj[0, :6] = (rng.uniform(-6, -2), 10.0 + rng.uniform(-1, 1), rng.uniform(10, 30),
                     rng.uniform(-1, 1), 2.0, 0.3)
        pj[0, collisions.P_S0], pj[0, collisions.P_S1] = 0.0, h
        collisions.end_piece(pj[0], c)
        grid = np.linspace(0, h, 2001)

        def gap(s):
            d = _position(pi, 2, s, c) - _position(pj, 1, s, c)
            return d @ d - R * R

        f = np.array([gap(s) for s in grid])
        if f[0] <= 0:
            continue
        bi = np.array([collisions.flight_bounds(p, p[collisions.P_S1] - p[collisions.P_S0], c)
                       for p in pi])
        bj = np.array([collisions.flight_bounds(pj[0], h, c), np.zeros(collisions.N_BOUNDS)])
        s, ki, kj = collisions.pieces_first_contact(pi, 2, bi, pj, 1, bj, 0.0, R, c,
                                                    np.empty((2, collisions.N_PIECE)),
                                                    np.empty((collisions.MIN_WINDOW_LEVEL + 2, 8)))
        inside = np.nonzero(f <= 0)[0]
        if inside.size == 0:
            assert s == -1.0 or gap(s) <= 1e-9
            continue
        hi = _bisected_first_contact(gap, grid[inside[0] - 1], grid[inside[0]])
        assert s == pytest.approx(hi, abs=1e-9)
        assert ki == (0 if s <= pi[0, collisions.P_S1] else 1) and kj == 0
        checked += ki == 1
    assert checked > 5


def test_flight_bounds_contain_the_sampled_flight():
    """The bounds of a piece (from its start and its end state, end_piece) hold every state
    along it, sampled densely with flight.state itself: x, y, vx, vy and U(y)."""
    rng = np.random.default_rng(8)
    h, c = 0.25, C_D
    checked = 0
    for _ in range(200):
        u, g = rng.uniform(-5, 50), rng.uniform(-1, 5)
        row = _piece(rng.uniform(-100, 100), rng.uniform(2, 500), rng.uniform(-30, 300),
                     rng.uniform(-60, 60), u=u, g=g, h=h)
        if flight.apex_time(row[3], c) <= h:
            continue                 # (a piece has no apex)
        b = collisions.flight_bounds(row, h, c)
        s = np.linspace(0, h, 401)
        x, y, vx, vy = (np.array(v) for v in zip(*(flight.state(t, *row[:4], c, u, g) for t in s)))
        tol = 1e-9 * (1 + np.abs(b))
        assert np.all(vx >= b[0] - tol[0]) and np.all(vx <= b[1] + tol[1])
        assert np.all(vy >= b[2] - tol[2]) and np.all(vy <= b[3] + tol[3])
        U = u + g * (y - row[1])
        assert np.all(U >= b[4] - tol[4]) and np.all(U <= b[5] + tol[5])
        assert np.all(x >= b[6] - tol[6]) and np.all(x <= b[7] + tol[7])
        assert np.all(y >= b[8] - tol[8]) and np.all(y <= b[9] + tol[9])
        checked += 1
    assert checked > 100
