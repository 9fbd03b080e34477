"""The analytical PT family (Appendix A, C): ends, identities, fixed points, threshold."""
import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from saltpipe.params import AnalyticFamilyOptions, Flow
from saltpipe.pt import flight
from saltpipe.pt.analytic import (
    STATUS_CONVERGED, STATUS_NO_TRANSPORT, analytic_family, analytic_solution,
    critical_shields, fluid_stress_bed)
from saltpipe.pt.stability import jump_map

CASES = [Flow(100.0, 0.05), Flow(100.0, 0.075), Flow(60.0, 0.05)]


@pytest.fixture(scope="module")
def families():
    from saltpipe.params import PAPER_REBOUND_LAW
    return {f: analytic_family(f, PAPER_REBOUND_LAW, AnalyticFamilyOptions(members=201))
            for f in CASES}


@pytest.mark.parametrize("flow", CASES, ids=str)
def test_hold_up_vanishes_at_both_ends_and_is_positive_inside(families, flow):
    fam = families[flow]
    assert fam.status == STATUS_CONVERGED
    m = fam.members
    w = m["rebound_vy"]
    assert np.all(np.diff(w) > 0)
    assert w[0] == fam.scalars["rebound_vy_min"] and w[-1] == fam.scalars["rebound_vy_max"]
    m_max = fam.scalars["fold_hold_up"]
    assert abs(m["hold_up"][0]) < 1e-12 * m_max and abs(m["hold_up"][-1]) < 1e-12 * m_max
    assert np.all(m["hold_up"][1:-1] > 0)
    # at the ends the fluid carries the whole stress: S(0) = Sh
    np.testing.assert_allclose(m["fluid_stress_bed"][[0, -1]], flow.Sh, rtol=1e-12)
    # the fold is the largest hold-up of the family
    assert m_max == pytest.approx(m["hold_up"].max(), rel=1e-14)


@pytest.mark.parametrize("flow", CASES, ids=str)
def test_bed_stresses_follow_the_two_species_definitions(families, flow):
    """s(0) from (2.8) with the stored c+(0), c-(0) equals Sh - S(0) (2.7, A22), and the
    fluxes balance (2.9): c+ xi_y+ = -c- xi_y- = Phi."""
    m = families[flow].members
    c_up = m["concentration_bed_ascending"]
    c_down = m["concentration_bed"] - c_up
    s_28 = -(c_up * m["rebound_vy"] * m["rebound_vx"] + c_down * m["impact_vy"] * m["impact_vx"])
    np.testing.assert_allclose(s_28, flow.Sh - m["fluid_stress_bed"], rtol=1e-10, atol=1e-15)
    np.testing.assert_allclose(c_up * m["rebound_vy"], -c_down * m["impact_vy"], rtol=1e-12)
    phi = m["vertical_mass_flux"]
    np.testing.assert_allclose(m["particle_stress_bed"], phi * (m["impact_vx"] - m["rebound_vx"]),
                               rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("w", [3.0, 6.0, 20.0])
def test_hold_up_and_flux_integrals(law, paper_flow, w):
    """M = int_0^H (c+ + c-) dy and Q = int_0^H (c+ xi_x+ + c- xi_x-) dy, integrated over
    y with c+- = Phi / |xi_y+-(y)| (2.9), equal M = Phi t_f and Q = Phi L (A24)-(A25).
    The substitution y = H (1 - sigma^2) removes the 1/sqrt(H - y) apex singularity."""
    sol = analytic_solution(w, paper_flow, law)
    drag = paper_flow.drag
    H, t_m, t_f = (float(sol[k]) for k in ("jump_height", "apex_time", "flight_time"))
    phi, u0, shear = (float(sol[k]) for k in ("vertical_mass_flux", "rebound_vx", "fluid_shear_rate"))

    def time_at(y, ascending):
        lo, hi = (0.0, t_m) if ascending else (t_m, t_f)
        if y >= H:
            return t_m
        return brentq(lambda t: flight.height(t, w, drag) - y, lo, hi, xtol=1e-15, rtol=1e-15)

    def integrand(sigma, ascending, weight):
        y = H * (1.0 - sigma**2)
        t = time_at(y, ascending)
        vy = abs(flight.vertical_velocity(t, w, drag))
        return 2 * H * sigma * phi / vy * weight(t)

    one = lambda t: 1.0  # noqa: E731
    vx = lambda t: flight.horizontal_velocity(t, u0, w, shear, drag)  # noqa: E731
    hold_up = sum(quad(integrand, 0, 1, args=(a, one), epsabs=0, epsrel=1e-11)[0] for a in (True, False))
    flux = sum(quad(integrand, 0, 1, args=(a, vx), epsabs=0, epsrel=1e-11)[0] for a in (True, False))
    assert hold_up == pytest.approx(float(sol["hold_up"]), rel=1e-8)
    assert flux == pytest.approx(float(sol["flux"]), rel=1e-8)


@pytest.mark.parametrize("flow", CASES, ids=str)
def test_members_are_fixed_points_of_the_jump_map(families, flow, law):
    m = families[flow].members
    state = np.stack([m["rebound_vx"], m["rebound_vy"]], axis=-1)
    mapped = jump_map(state, m["hold_up"], flow, law)
    rel = np.max(np.abs(mapped - state) / np.abs(state), axis=-1)
    assert np.max(rel) < 1e-10


def test_small_hold_up_law_c7_is_approached_as_1_over_beta2(law):
    """(C7) is the large-beta limit of Q/M = L/t_f at the stable end (beta = C_D w).
    The relative gap times beta^2 should tend to a constant as St grows. At St <= 100 the
    asymptotic regime is not reached yet (beta ~ 7 at St = 100, 3 at St = 60)."""
    def scaled_gap(St):
        fam = analytic_family(Flow(St, 0.05), law, AnalyticFamilyOptions(members=11))
        s = fam.scalars
        beta = 18.0 / St * s["rebound_vy_max"]
        gap = s["flux_per_hold_up_stable_end"] / s["flux_per_hold_up_c7"] - 1.0
        return gap * beta**2, gap

    g100, gap100 = scaled_gap(100.0)
    g200, _ = scaled_gap(200.0)
    g400, _ = scaled_gap(400.0)
    g1000, gap1000 = scaled_gap(1000.0)
    assert abs(gap1000) < 1e-4 < abs(gap100)          # the law gets better as St grows ...
    assert abs(g1000 - g400) < 0.03 * abs(g1000)        # ... with a gap ~ const / beta^2
    assert abs(g1000 - g400) < abs(g400 - g200) < abs(g200 - g100)


def test_critical_shields_scales_as_St_minus_2(law):
    """With beta = C_D w every velocity of a member scales as 1/C_D, its shear U(H)/H as
    C_D, so S(0) = U(H)/(St H) = St^-2 f(beta): Sh_c St^2 = min f is the same for every St.
    Each Sh_c here is found independently (its own scan and minimisation)."""
    values = [critical_shields(St, law) for St in (10.0, 33.0, 100.0, 370.0, 1000.0)]
    assert all(v.status == STATUS_CONVERGED for v in values)
    scaled = np.array([v.critical_shields * v.St**2 for v in values])
    np.testing.assert_allclose(scaled, scaled[0], rtol=1e-9)
    beta_c = np.array([18.0 / v.St * v.rebound_vy for v in values])
    np.testing.assert_allclose(beta_c, beta_c[0], rtol=1e-4)  # flat minimum: sqrt(eps)-ish
    # it is a minimum of S(0)(w)
    v = values[2]
    assert fluid_stress_bed(0.9 * v.rebound_vy, v.St, law) > v.critical_shields
    assert fluid_stress_bed(1.1 * v.rebound_vy, v.St, law) > v.critical_shields


def test_below_threshold_gives_an_empty_family_with_a_status(law):
    sh_c = critical_shields(20.0, law).critical_shields
    fam = analytic_family(Flow(20.0, 0.99 * sh_c), law)
    assert fam.status == STATUS_NO_TRANSPORT
    assert "threshold" in fam.message and fam.members == {}


@pytest.mark.parametrize("factor", [1.0 + 1e-6, 1.01, 10.0])
def test_near_and_far_above_threshold_converge(law, factor):
    sh_c = critical_shields(100.0, law).critical_shields
    fam = analytic_family(Flow(100.0, factor * sh_c), law, AnalyticFamilyOptions(members=21))
    assert fam.status == STATUS_CONVERGED, fam.message
    m = fam.members
    assert np.all(np.isfinite(m["hold_up"])) and np.all(m["hold_up"][1:-1] > 0)
    assert m["rebound_vy"][0] < fam.scalars["critical_rebound_vy"] < m["rebound_vy"][-1]
