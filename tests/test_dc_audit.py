"""The DC run's validity audit (dc/audit.py), its statuses (dc/results.run_status) and the
numerics that follow the run (dc/scaling.py).

Each check fires on a tiny run built to trip it, by its own flag: a soft contact (the
overlap), a fluid grid too low (the grid), a window too short (the flights), a step
budget too small (the stalls). The helpers are checked against numbers computed here."""
import math

import numpy as np
import pytest

from saltpipe.dc import audit, kernel
from saltpipe.dc.results import (STATUS_CONVERGED, STATUS_FAILED, STATUS_FLAGS, STATUS_INVALID,
                                 STATUS_NOT_STEADY, STATUS_RUNAWAY, STATUS_WARNED, run_status)
from saltpipe.dc.run import DCOptions, simulate
from saltpipe.dc.scaling import (GRID_HEIGHTS, MAX_GRID_HEIGHT, REFERENCE_IMPACT_SPEED, Member,
                                 scaled_contact, scaled_options)
from saltpipe.dem.bed import make_bed
from saltpipe.dem.contact import normal_restitution
from saltpipe.params import AuditBounds, ContactLaw

#: a tiny run of the paper's St = 60, Sh = 0.05 (impacts slow enough that a contact carries
#: a particle under 0.05 d: the travel check passes): 3 particles in 128 d, short windows
TINY = dict(domain_length=128.0, grid_height=1000.0, transient_min=100.0, steady_window=100.0,
            averaging_time=1000.0, max_time=2000.0, block_time=50.0, checkpoint_interval=1000.0)


def _run(contact=ContactLaw(), M=1.2e-2, seed=5, **changes):
    return simulate(60.0, 0.05, M, DCOptions(**{**TINY, **changes}), make_bed("regular", 64),
                    contact, seed=seed)


def _travel(out) -> float:
    """The reference's impact speeds times t_c over d, computed here: its 99th percentile."""
    from saltpipe.dem.contact import contact_time

    b = out["bounces"]
    speed = np.hypot(b["impact_vx"], b["impact_vy"])
    return float(np.percentile([v * contact_time(1e7, 181.8, d**3) / d
                                for v, d in zip(speed, b["diameter"])], 99))


@pytest.fixture(scope="module")
def reference():
    """The tiny run as configured: every check passes (the base of the four below)."""
    return _run()


def _flagged(out) -> dict:
    return {name: out["audit"][f"check_{name}"] for name in audit.CHECKS}


def test_the_tiny_reference_run_passes_every_check(reference):
    checks = _flagged(reference)
    assert all(v == audit.CHECK_PASS for v in checks.values()), checks
    assert reference["meta"]["status"] == STATUS_CONVERGED
    assert reference["audit"]["contact_travel_p99"] == pytest.approx(_travel(reference), rel=1e-9)


def test_a_fast_impact_trips_the_travel_check():
    """The high-St case St = 400, Sh = 0.05 skims the bed at speeds near 800: a contact
    time carries it past several bed spheres' widths (travel ~ 800 x 1e-3 / 1 = 0.8 or more):
    the travel check fails, while the overlap (the normal speed is small) passes."""
    out = simulate(400.0, 0.05, 2e-3, DCOptions(**{**TINY, "grid_height": 4000.0}),
                   make_bed("regular", 64), ContactLaw(), seed=3)
    a = out["audit"]
    assert a["contact_travel_p99"] > 0.3, a["contact_travel_p99"]
    assert a["check_travel"] in (audit.CHECK_WARN, audit.CHECK_FAIL)
    assert a["check_overlap"] == audit.CHECK_PASS


def test_a_soft_contact_trips_the_overlap_check(reference):
    """k_n = 1e3 (gamma_n kept at the bed's restitution: gamma ~ sqrt(k_n)): the overlap of
    an impact at speed v is about v sqrt(m / k_n) e^(-...) ~ 0.03 v, far above 5 % of d."""
    factor = 1e3 / 1e7
    soft = ContactLaw(k_n=1e3, gamma_n=181.8 * math.sqrt(factor), gamma_t=181.8 * math.sqrt(factor))
    assert normal_restitution(soft.k_n, soft.gamma_n, 1.0) == pytest.approx(
        normal_restitution(1e7, 181.8, 1.0))
    out = _run(soft)
    checks = _flagged(out)
    assert checks["overlap"] in (audit.CHECK_WARN, audit.CHECK_FAIL)
    assert out["audit"]["contact_overlap_p99"] > 0.05
    assert out["audit"]["contact_overlap_max"] >= out["audit"]["contact_overlap_p99"]
    # the reference's overlap, about v sqrt(m / k_n) with impact speeds of 10-30: 1 % of d
    assert 0.003 < reference["audit"]["contact_overlap_p99"] < 0.03
    assert out["meta"]["status"] in (STATUS_WARNED, STATUS_INVALID)


def test_a_grid_too_low_trips_the_grid_check_alone(reference):
    top = reference["audit"]["grid_fraction"] * TINY["grid_height"]
    out = _run(grid_height=1.4 * top)          # the highest particle at ~0.7 of the grid
    checks = _flagged(out)
    assert checks["grid"] == audit.CHECK_WARN, (checks, out["audit"]["grid_fraction"])
    assert checks["overlap"] == checks["flights"] == checks["stalls"] == audit.CHECK_PASS
    assert out["meta"]["status"] == STATUS_WARNED


def test_a_window_too_short_trips_the_flights_check(reference):
    """A window of 50 t.u.: fewer than 20 mean flight times."""
    out = _run(averaging_time=50.0, max_time=1000.0)
    checks = _flagged(out)
    assert checks["flights"] == audit.CHECK_WARN
    tf = out["jumps"]["flight_time"].mean()
    assert out["audit"]["flights_per_particle"] == pytest.approx(out["meta"]["averaging_time"] / tf)
    assert checks["overlap"] == checks["grid"] == checks["stalls"] == audit.CHECK_PASS


def test_a_step_budget_too_small_stalls_a_particle_by_its_guard(caplog):
    """stall_step_budget tiny and no freezing: a particle resting on the bed takes the whole
    interval's contact steps, past the budget's 1000: a stall by the guard 'step budget'."""
    with caplog.at_level("ERROR", logger="saltpipe.dc"):
        out = _run(M=5e-2, stall_step_budget=1e-9, freeze_speed=0.0)
    a = out["audit"]
    assert a["stalls_step_budget"] > 0 and a["stalls_cycles"] == 0
    assert a["check_stalls"] == audit.CHECK_FAIL
    assert out["meta"]["status"] == STATUS_FAILED
    assert a["stall_guard"] == kernel.GUARD_BUDGET
    assert "step budget" in caplog.text and "dc.stall_step_budget" in caplog.text


def test_a_window_that_starts_in_the_transient_trips_the_drift_check():
    """Steady declared at once (any change of the flux accepted): the window opens while the
    particles still climb from rest, and its second half carries more flux than its first."""
    out = _run(transient_min=0.0, steady_window=50.0, steady_tolerance=100.0,
               averaging_time=300.0, max_time=1000.0)
    assert out["meta"]["steady_time"] <= 150.0
    assert out["audit"]["check_drift"] == audit.CHECK_WARN, out["audit"]["flux_drift"]
    assert out["audit"]["check_overlap"] == out["audit"]["check_stalls"] == audit.CHECK_PASS


def test_the_window_extends_to_min_flights_with_auto_scaling():
    """dc.scaling = auto: a window configured at 50 t.u. grows, chunk by chunk, until it
    holds dc.audit.min_flights mean flight times (here 40)."""
    bounds = AuditBounds(min_flights=40.0)
    out = _run(averaging_time=50.0, max_time=3000.0, scaling="auto", audit=bounds)
    assert out["audit"]["flights_per_particle"] >= 40.0
    assert out["meta"]["averaging_time"] > 50.0
    assert out["audit"]["check_flights"] == audit.CHECK_PASS


def test_half_drift_and_block_correlation_against_hand_computed_values():
    blocks = np.array([1.0, 1.2, 0.8, 1.0, 2.0, 2.2, 1.8, 2.0])
    first, second = blocks[:4], blocks[4:]
    se = math.sqrt(first.var(ddof=1) / 4 + second.var(ddof=1) / 4)
    assert audit.half_drift(blocks) == pytest.approx(1.0 / se)
    assert math.isnan(audit.half_drift(blocks[:3]))
    x = blocks - blocks.mean()
    assert audit.block_correlation(blocks) == pytest.approx(np.sum(x[:-1] * x[1:]) / np.sum(x * x))
    rng = np.random.default_rng(1)
    assert abs(audit.block_correlation(rng.normal(size=4000))) < 0.05


def test_percentile_leaves_out_the_non_finite():
    assert audit.percentile([1.0, np.nan, 3.0], 50) == 2.0
    assert math.isnan(audit.percentile([]))


@pytest.mark.parametrize("status, checks, expected", [
    (STATUS_CONVERGED, {}, STATUS_CONVERGED),
    (STATUS_CONVERGED, {"drift": audit.CHECK_WARN}, STATUS_WARNED),
    (STATUS_CONVERGED, {"overlap": audit.CHECK_FAIL}, STATUS_INVALID),
    (STATUS_NOT_STEADY, {"drift": audit.CHECK_WARN}, STATUS_NOT_STEADY),
    (STATUS_NOT_STEADY, {"overlap": audit.CHECK_FAIL}, STATUS_INVALID),
    (STATUS_CONVERGED, {"stalls": audit.CHECK_FAIL, "grid": audit.CHECK_WARN}, STATUS_FAILED),
    (STATUS_RUNAWAY, {"stalls": audit.CHECK_FAIL}, STATUS_RUNAWAY),
    (STATUS_CONVERGED, {"flights": audit.CHECK_NOT_MEASURED}, STATUS_CONVERGED),
])
def test_run_status_from_the_drivers_and_the_checks(status, checks, expected):
    verdicts = {f"check_{name}": checks.get(name, audit.CHECK_PASS) for name in audit.CHECKS}
    assert STATUS_FLAGS[run_status(status, verdicts)] == STATUS_FLAGS[expected]


def test_the_stall_message_names_the_guard_the_impact_and_the_key():
    record = np.zeros(kernel.N_AUDIT)
    record[[kernel.X_STALL_T, kernel.X_STALL_P, kernel.X_STALL_GUARD, kernel.X_STALL_IMPACT_SPEED,
            kernel.X_STALL_OVERLAP, kernel.X_STALL_SPEED]] = 157.8, 17, kernel.GUARD_CYCLES, 5284.0, 0.12, 5284.0
    counters = np.zeros(kernel.N_COUNTERS, np.int64)
    counters[kernel.C_STALLS] = counters[kernel.C_STALL_CYCLES] = 16
    text = audit.stall_message(record, counters)
    for part in ("16 particle-intervals", "cycles 16", "t = 157.8", "particle 17", "'cycles'",
                 "5284", "0.12 d", "dc.stall_max_cycles", "dc.k_n_scaling"):
        assert part in text, (part, text)
    record[kernel.X_STALL_GUARD] = kernel.GUARD_NONFINITE
    assert "no key applies" in audit.stall_message(record, counters)
    # the cycles guard on a bounce that never took a contact step: the chatter of a fault
    record[kernel.X_STALL_GUARD], record[kernel.X_STALL_OVERLAP] = kernel.GUARD_CYCLES, 0.0
    assert "never took a contact step" in audit.stall_message(record, counters)


# --- numerics that follow the run (dc/scaling.py) ----------------------------------------
MAIN = Member(flight_time=16.0, jump_height=100.0, impact_speed=150.0, hold_up=1e-3)


def test_auto_scaling_follows_the_members_flight_height_and_speed():
    opts = DCOptions(scaling="auto")
    member = Member(flight_time=200.0, jump_height=1700.0, impact_speed=1600.0, hold_up=1e-3)
    scaled, lines = scaled_options(opts, member, MAIN)
    factor = 200.0 / 16.0
    assert scaled.max_time == math.ceil(opts.max_time * factor / opts.block_time) * opts.block_time
    assert scaled.max_time % opts.block_time == 0 and scaled.max_time >= opts.max_time * factor
    assert scaled.steady_window == math.ceil(opts.steady_window * factor / opts.block_time) * opts.block_time
    assert scaled.grid_height == GRID_HEIGHTS * 1700.0
    assert scaled.stall_step_budget == pytest.approx(
        opts.stall_step_budget * 1600.0 / REFERENCE_IMPACT_SPEED)
    assert scaled.averaging_time == opts.averaging_time     # (the window grows in the run)
    assert "max_time 6000 -> 75000" in lines[0]
    # never below the settings as written; a grid capped at the schema's bound
    small = Member(flight_time=4.0, jump_height=1e5, impact_speed=5.0, hold_up=1e-3)
    low, lines = scaled_options(opts, small, MAIN)
    assert (low.max_time, low.steady_window, low.transient_min) == (
        opts.max_time, opts.steady_window, opts.transient_min)
    assert low.grid_height == MAX_GRID_HEIGHT and "capped" in lines[-1]


def test_fixed_scaling_or_no_stable_member_keeps_the_settings():
    opts = DCOptions()
    assert scaled_options(opts, MAIN, MAIN) == (opts, [])
    auto = DCOptions(scaling="auto")
    kept, lines = scaled_options(auto, None, MAIN)
    assert kept == auto and "no stable numerical PT member" in lines[0]


def test_overlap_scaling_keeps_the_restitution_and_the_expected_overlap():
    contact = ContactLaw()
    member = Member(flight_time=100.0, jump_height=1e3, impact_speed=1500.0, hold_up=1e-3)
    scaled, _ = scaled_contact(contact, "overlap", member, MAIN)
    assert scaled.k_n == pytest.approx(contact.k_n * 100.0)
    for m_eff in (1.0, 0.5):
        assert normal_restitution(scaled.k_n, scaled.gamma_n, m_eff) == pytest.approx(
            normal_restitution(contact.k_n, contact.gamma_n, m_eff), rel=1e-12)
    # the overlap scale v sqrt(m / k_n) is the main case's
    assert 1500.0 / math.sqrt(scaled.k_n) == pytest.approx(150.0 / math.sqrt(contact.k_n))
    assert scaled_contact(contact, "none", member, MAIN) == (contact, [])
    slower = Member(flight_time=10.0, jump_height=50.0, impact_speed=100.0, hold_up=1e-3)
    assert scaled_contact(contact, "overlap", slower, MAIN)[0].k_n == contact.k_n   # never softer
