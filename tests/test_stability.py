"""Linear stability of the analytical PT (Appendix B): closed form against finite
differences, and the change of stability at the fold."""
import numpy as np
import pytest

from saltpipe.params import AnalyticFamilyOptions, Flow
from saltpipe.pt.analytic import analytic_family
from saltpipe.pt.stability import (
    classify, flight_jacobian, flight_to_impact, jacobian_closed_form,
    jacobian_finite_difference, jump_map)
from saltpipe.rebound import rebound_jacobian_small_angle, rebound_velocity

CASES = [Flow(100.0, 0.05), Flow(100.0, 0.075), Flow(60.0, 0.05), Flow(400.0, 0.01)]


@pytest.fixture(scope="module")
def families():
    from saltpipe.params import PAPER_REBOUND_LAW
    return {f: analytic_family(f, PAPER_REBOUND_LAW, AnalyticFamilyOptions(members=101))
            for f in CASES}


def _rel_err(a, b):
    return np.max(np.abs(a - b), axis=(-2, -1)) / np.max(np.abs(b), axis=(-2, -1))


@pytest.mark.parametrize("flow", CASES, ids=str)
def test_closed_form_jacobian_matches_finite_differences(families, flow, law):
    m = families[flow].members
    ux, w, M = m["rebound_vx"], m["rebound_vy"], m["hold_up"]
    state = np.stack([ux, w], -1)
    jac = jacobian_closed_form(ux, w, M, flow, law)
    fd = jacobian_finite_difference(lambda z: jump_map(z, M, flow, law), state, 1e-6)
    assert np.max(_rel_err(jac, fd)) < 1e-6
    # the two factors separately: A (rebound, B5-B8) and B (flight, B9-B11)
    vx, vy = flight_to_impact(ux, w, M, flow)
    a_fd = jacobian_finite_difference(
        lambda z: np.stack(rebound_velocity(law, z[..., 0], z[..., 1], True), -1),
        np.stack([vx, vy], -1), 1e-6)
    assert np.max(_rel_err(rebound_jacobian_small_angle(law, vx, vy), a_fd)) < 1e-6
    b_fd = jacobian_finite_difference(
        lambda z: np.stack(flight_to_impact(z[..., 0], z[..., 1], M, flow), -1), state, 1e-6)
    assert np.max(_rel_err(flight_jacobian(ux, w, M, flow), b_fd)) < 1e-6


def test_finite_differences_converge_at_second_order(paper_flow, law):
    """Central differences: the error against the closed form falls as step^2 until
    round-off takes over."""
    fam = analytic_family(paper_flow, law, AnalyticFamilyOptions(members=11))
    m = fam.members
    i = 8
    state = np.array([m["rebound_vx"][i], m["rebound_vy"][i]])
    M = m["hold_up"][i]
    exact = jacobian_closed_form(state[0], state[1], M, paper_flow, law)
    errors = [float(_rel_err(jacobian_finite_difference(
        lambda z: jump_map(z, M, paper_flow, law), state, h), exact)) for h in (1e-2, 5e-3)]
    order = np.log2(errors[0] / errors[1])
    assert 1.8 < order < 2.2


@pytest.mark.parametrize("flow", CASES, ids=str)
def test_stability_changes_exactly_at_the_fold(families, flow):
    """At a fold of the fixed points in M, J - I is singular: an eigenvalue equals 1
    there. The largest |eigenvalue| crosses 1 where M is largest; the low-w branch is
    unstable, the high-w branch stable (the paper's upper Q-M branch, §3.1)."""
    fam = families[flow]
    s, m = fam.scalars, fam.members
    w_fold = s["fold_rebound_vy"]
    assert s["stability_boundary_rebound_vy"] == pytest.approx(w_fold, rel=1e-6)
    i = int(np.argmax(m["hold_up"]))
    assert m["max_abs_eigenvalue"][i] == pytest.approx(1.0, abs=1e-6)
    w = m["rebound_vy"]
    assert np.all(m["stable"][w < w_fold * (1 - 1e-6)] == 0)
    assert np.all(m["stable"][w > w_fold * (1 + 1e-6)] == 1)


def test_classify_flags_eigenvalues_by_modulus():
    jac = np.array([[[0.5, 0.0], [0.0, -0.9]], [[0.0, -1.2], [1.2, 0.0]], [[1.0, 0.3], [0.0, 0.2]]])
    eig, max_abs, stable = classify(jac)
    np.testing.assert_allclose(max_abs, [0.9, 1.2, 1.0])
    np.testing.assert_array_equal(stable, [1, 0, 0])
    assert np.iscomplexobj(eig)


def test_dc_points_above_or_below_the_unstable_branch():
    """A line Q = M on the unstable members between M = 1 and 3: a point at M = 2 is above
    it with Q = 2.5 and below with Q = 1.5; points outside the branch's range do not count."""
    from saltpipe.pt.stability import above_unstable_branch

    M = np.array([0.5, 1.0, 2.0, 3.0])
    Q = np.array([9.0, 1.0, 2.0, 3.0])
    stable = np.array([True, False, False, False])
    assert above_unstable_branch(M, Q, stable, [2.0, 5.0], [2.5, 0.0])
    assert not above_unstable_branch(M, Q, stable, [2.0], [1.5])
    assert above_unstable_branch(M, Q, np.ones(4, bool), [2.0], [0.0])   # no unstable member
