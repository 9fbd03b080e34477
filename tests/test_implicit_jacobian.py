"""The stability Jacobian of the numerical PT from its collocation solution (no re-solve):
the scheme's sensitivity against a closed form and its convergence order, the w-derivative
of the right-hand side against differences of rebuilt geometries, and the whole Jacobian
against central differences of re-solves (the method it replaced, independent of it)."""
import numpy as np
import pytest

from saltpipe.params import PAPER_REBOUND_LAW, Flow
from saltpipe.pt import collocation
from saltpipe.pt import numeric as nm
from saltpipe.pt.analytic import critical_shields

FLOW = Flow(100.0, 0.05)
OPTIONS = nm.NumericOptions(members=21, step_check_every=1000, cap_check_every=1000)


@pytest.fixture(scope="module")
def family():
    fam = nm.numeric_family(FLOW, PAPER_REBOUND_LAW, OPTIONS)
    assert fam.status == nm.STATUS_CONVERGED
    return fam


def _exponential_sensitivity_error(nodes: int, theta: float = 1.3) -> float:
    """y' = theta y, y(0) = 1 on [0, 1]: dy/dtheta = x exp(theta x). The scheme's
    sensitivity, linearised at the exact solution on a uniform mesh, against it."""
    x = np.linspace(0.0, 1.0, nodes)
    y = np.exp(theta * x)[None, :]
    f = theta * y
    _, y_mid = collocation.midpoints(x, y, f)
    jac, jac_mid = np.full((1, 1, nodes), theta), np.full((1, 1, nodes - 1), theta)
    dpar, dpar_mid = y[:, None, :], y_mid[:, None, :]
    bc_a, bc_b, bc_par = np.ones((1, 1)), np.zeros((1, 1)), np.zeros((1, 1))
    dy = collocation.solution_sensitivity(x, jac, jac_mid, dpar, dpar_mid, bc_a, bc_b, bc_par)
    return float(np.max(np.abs(dy[0, 0] - x * np.exp(theta * x))))


def test_the_schemes_sensitivity_converges_at_fourth_order():
    errors = [_exponential_sensitivity_error(n) for n in (6, 11, 21, 41)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert errors[-1] < 1e-7
    assert np.all(orders > 3.7) and np.all(orders < 4.5), orders


def test_the_sensitivity_of_a_polynomial_solution_is_exact():
    """y0' = y1, y1' = theta, y0(0) = y0(1) = 0: y0 = theta (x^2 - x) / 2, which the
    fourth-order scheme reproduces on any mesh, and so its derivative in theta."""
    x = np.array([0.0, 0.1, 0.35, 0.4, 0.8, 1.0])
    m = x.size
    jac = np.zeros((2, 2, m))
    jac[0, 1] = 1.0
    dpar = np.zeros((2, 1, m))
    dpar[1, 0] = 1.0
    bc_a, bc_b = np.array([[1.0, 0.0], [0.0, 0.0]]), np.array([[0.0, 0.0], [1.0, 0.0]])
    dy = collocation.solution_sensitivity(x, jac, jac[:, :, :-1], dpar, dpar[:, :, :-1], bc_a,
                                          bc_b, np.zeros((2, 1)))
    assert dy[0, 0] == pytest.approx((x**2 - x) / 2, abs=1e-14)
    assert dy[1, 0] == pytest.approx(x - 0.5, abs=1e-14)


def test_the_rebound_velocity_derivative_of_the_right_hand_side(family):
    """d rhs / d w at fixed state and M against central differences of the right-hand side
    with the geometry rebuilt at w -+ h (exact apex coordinates, Phi = M / t_f(w))."""
    m = next(m for m in family.members if m.converged and m.vertical_flux > 0 and m.w > 5)
    geo = m.geometry
    hold_up = m.vertical_flux * geo.flight_time
    sigma = np.linspace(0.02, 1.0, 50)
    state = np.array([np.interp(sigma, m.sigma, row) for row in m.state])
    cap = OPTIONS.concentration_cap
    h = 1e-5 * m.w

    def at(w):
        g = nm.Geometry.of(w, FLOW, PAPER_REBOUND_LAW)
        return nm.rhs(sigma, state, hold_up / g.flight_time, g, FLOW, cap, exact=True)

    fd = (at(m.w + h) - at(m.w - h)) / (2 * h)
    closed = nm.rhs_rebound_vy_derivative(sigma, state, m.vertical_flux, geo, FLOW, cap)
    scale = np.max(np.abs(fd), axis=1, keepdims=True)
    assert np.max(np.abs(closed - fd) / scale) < 1e-6


def test_the_implicit_jacobian_matches_central_differences_of_re_solves(family):
    """On every collocation member, strict and relaxed, across the fold: |eigenvalue| within
    1e-5 (the re-solves' differences carry their own error of ~1e-6)."""
    checked = 0
    for m in family.members:
        if not (m.converged and np.isfinite(m.tolerance)):
            continue
        implicit = nm.implicit_jacobian(m, FLOW, PAPER_REBOUND_LAW, OPTIONS)
        fd, _ = nm.numeric_jacobian(m, FLOW, PAPER_REBOUND_LAW, OPTIONS, check=False)
        assert nm.jacobian_discrepancy(implicit, fd) < 2e-5, m.w
        lam = [np.max(np.abs(np.linalg.eigvals(j))) for j in (implicit, fd)]
        assert abs(lam[0] - lam[1]) <= 1e-5 * max(lam[1], 1.0), (m.w, lam)
        checked += 1
    assert checked >= 15


def test_the_family_stability_records_its_check(family):
    stab = nm.family_stability(family, nm.NumericOptions(members=21, step_check_every=5))
    check = stab["jacobian_step_check"]
    done = np.isfinite(check)
    assert done.sum() >= 3 and np.all(check[done] < 2e-5)
    assert stab["stability_changes"] == 1


def test_no_member_with_a_negative_vertical_flux_is_called_converged(monkeypatch):
    """Far above the threshold at St = 20 (120 Sh_c) the continuation towards the low-w end
    finds solutions with Phi < 0 (-0.04 to -1e5): solutions of the equations, not
    trajectories (c = Phi (1/xi_y+ - 1/xi_y-) < 0). They were set to M = 0 as if rounded at
    an M = 0 end; every one beyond rounding is now flagged, and the family says so."""
    from saltpipe.pt import family as family_module

    raw = {}
    real = nm.solve_member

    def spy(w, *args, **kwargs):
        member = real(w, *args, **kwargs)
        raw[float(w)] = member.vertical_flux
        return member

    monkeypatch.setattr(family_module, "solve_member", spy)
    threshold = critical_shields(20.0, PAPER_REBOUND_LAW, small_angle=False).critical_shields
    fam = nm.numeric_family(Flow(20.0, 120.0 * threshold), PAPER_REBOUND_LAW,
                            nm.NumericOptions(members=9, step_check_every=1000, cap_check_every=1000))
    rounding = 1e-6 * fam.scalars["fold_hold_up"] + 1e-10
    negative = [m for m in fam.members if raw[m.w] * m.geometry.flight_time < -rounding]
    assert negative, "the case no longer shows the negative-flux solutions"
    assert all(m.status == nm.STATUS_NEGATIVE_FLUX and not m.converged for m in negative)
    assert all(m.vertical_flux >= 0 for m in fam.members if m.converged)
    assert f"{len(negative)} members with Phi < 0" in fam.message
    assert "no trajectory at the low-w end" in fam.message


def test_the_scalar_apex_coordinates_follow_the_vector_newton():
    """The shooting's right-hand side asks for one sigma at a time, through a float path:
    the same safeguarded Newton as the vector one, to its tolerance (1e-15)."""
    rng = np.random.default_rng(7)
    for beta in (1e-3, 0.5, 9.0, 500.0, 5e3):
        for s in np.concatenate([[0.0, 1e-300, 1e-12, 1.0], rng.random(40), 10 ** rng.uniform(-12, 0, 20)]):
            vector = nm.apex_coordinates(np.array([s, s]), beta)
            scalar = nm.apex_coordinates(np.array([s]), beta)
            for v, z in zip(vector, scalar):
                assert z.shape == (1,) and abs(z[0] - v[0]) <= 3e-15 * abs(v[0]), (beta, s)


def test_next_to_an_end_that_needed_shooting_collocation_starts_afresh():
    """St = 400, Sh = 120 Sh_c: the high-w end (M = 0) is solved by shooting, and from its
    solution the collocation of the member next to it diverges. Started again from the
    analytical solution it converges at the relaxed tolerance; it once went to shooting
    (27 s, or a failure after a 1e-15 change in the apex coordinates)."""
    from saltpipe.pt.analytic import family_ends

    threshold = critical_shields(400.0, PAPER_REBOUND_LAW, small_angle=False)
    flow = Flow(400.0, 120.0 * threshold.critical_shields)
    options = nm.NumericOptions()
    w_hi = family_ends(flow, PAPER_REBOUND_LAW, threshold.rebound_vy, small_angle=False)[1]
    end = nm.solve_member(w_hi, flow, PAPER_REBOUND_LAW, options)
    assert end.converged and "shooting" in end.message
    member = nm.solve_member(w_hi - 0.24, flow, PAPER_REBOUND_LAW, options, end)
    assert member.converged and member.tolerance == 100.0 * options.tolerance
    assert 0 < member.vertical_flux < 1e-6
