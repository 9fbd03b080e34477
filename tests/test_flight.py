"""The closed forms of Appendix A against a direct integration of (A1) and (A15)."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from saltpipe.pt import flight
from saltpipe.pt.analytic import trajectory_solution


@pytest.mark.parametrize("beta", [1e-3, 0.1, 1.0, 7.0, 50.0, 1e3])
def test_flight_time_solves_a6(beta):
    # (A6): tau = (1 + beta)(1 - exp(-tau)), root found here by bracketing, independently
    # of the Lambert-W form.
    tau = flight.scaled_flight_time(beta)
    ref = brentq(lambda s: s - (1 + beta) * (1 - np.exp(-s)), 1e-3 * beta, 2 * beta + 2,
                 xtol=1e-300, rtol=4 * np.finfo(float).eps)
    assert tau == pytest.approx(ref, rel=1e-13)


def test_flight_time_limits():
    # beta -> 0: the drag-free flight, t_f = 2 w (to O(beta)).
    drag, w = 0.18, 1e-4
    assert flight.flight_time(w, drag) == pytest.approx(2 * w, rel=1e-4)
    # beta -> inf: C_D t_f -> 1 + beta (the corrected (C2)).
    assert flight.scaled_flight_time(1e4) == pytest.approx(1 + 1e4, rel=1e-12)


@pytest.mark.parametrize("St, w", [(100.0, 100.0), (100.0, 6.0), (60.0, 2.0), (400.0, 80.0)])
def test_closed_forms_match_integration(law, St, w):
    """Integrate dxi/dt = (C_D (G y - xi_x), -1 - C_D xi_y) with the trajectory's own
    U(H)/H = G and compare with x(t_f) = L, y(t_M) = H, y(t_f) = 0 and the impact velocity
    of (A10)/(A7), to 1e-8."""
    sol = trajectory_solution(w, St, law)
    drag, shear = 18.0 / St, float(sol["fluid_shear_rate"])

    def rhs(t, z):
        x, y, u, v = z
        return [u, v, drag * (shear * y - u), -1.0 - drag * v]

    t_f, t_m = float(sol["flight_time"]), float(sol["apex_time"])
    ode = solve_ivp(rhs, (0.0, t_f), [0.0, 0.0, float(sol["rebound_vx"]), w],
                    method="DOP853", rtol=1e-13, atol=1e-14 * w, dense_output=True)
    x_f, y_f, u_f, v_f = ode.sol(t_f)
    scale_x, scale_v = float(sol["jump_length"]), float(sol["impact_speed"])
    assert abs(x_f - sol["jump_length"]) < 1e-8 * scale_x
    assert abs(y_f) < 1e-8 * float(sol["jump_height"])
    assert abs(ode.sol(t_m)[1] - sol["jump_height"]) < 1e-8 * float(sol["jump_height"])
    assert abs(ode.sol(t_m)[3]) < 1e-8 * w  # apex: xi_y = 0
    assert abs(u_f - sol["impact_vx"]) < 1e-8 * scale_v
    assert abs(v_f - sol["impact_vy"]) < 1e-8 * scale_v


def test_position_and_velocity_closed_forms_are_consistent():
    """x(t) of (A19) is the time integral of xi_x(t) of (A17); y(t) of (A3) of xi_y(t) (A2)."""
    drag, w, u0, shear = 0.18, 20.0, 3.0, 0.9
    t = np.linspace(0.0, float(flight.flight_time(w, drag)), 20001)
    u = flight.horizontal_velocity(t, u0, w, shear, drag)
    v = flight.vertical_velocity(t, w, drag)
    x_trap = np.concatenate([[0], np.cumsum(0.5 * (u[1:] + u[:-1]) * np.diff(t))])
    y_trap = np.concatenate([[0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))])
    x = flight.horizontal_position(t, u0, w, shear, drag)
    y = flight.height(t, w, drag)
    # trapezoid error ~ dt^2 |u''| t_f / 12: about 1e-6 of the scale here
    assert np.max(np.abs(x - x_trap)) < 1e-5 * np.max(np.abs(x))
    assert np.max(np.abs(y - y_trap)) < 1e-5 * np.max(y)


def test_flight_derivatives_match_finite_differences():
    drag, w, h = 0.18, 12.0, 1e-5
    t_f = lambda ww: flight.flight_time(ww, drag)  # noqa: E731
    fd = (t_f(w + h) - t_f(w - h)) / (2 * h)
    assert flight.flight_time_derivative(w, drag) == pytest.approx(fd, rel=1e-8)
    p = lambda ww: flight.shear_response(ww, t_f(ww), drag)  # noqa: E731
    fd = (p(w + h) - p(w - h)) / (2 * h)
    assert flight.shear_response_derivative(w, drag) == pytest.approx(fd, rel=1e-7)
