"""Flight of one particle between two bed contacts (paper Appendix A).

Dimensionless equations of motion of a particle with linear drag C_D = 18/St,
taking off from the bed (y = 0) at t = 0 with velocity (xi_x+(0), xi_y+(0)) = (u0, w):

    d xi_y / dt = -1 - C_D xi_y                 (A1)
    d xi_x / dt = C_D (U(y) - xi_x)             (A15)

The vertical motion does not depend on U and has a closed form in w alone (A2)-(A6).
The horizontal motion has a closed form for the linear profile U(y) = G y, G = U(H)/H
(A16)-(A19). Notation: beta = C_D w, s = C_D t, tau = C_D t_f, E = exp(-tau).

These functions are shared by the analytical and the numerical PT model; they accept
numpy arrays and broadcast.
"""
from __future__ import annotations

import numpy as np


def scaled_flight_time(beta):
    """tau = C_D t_f, the non-zero root of tau = (1 + beta)(1 - exp(-tau)) (A6).

    Closed form tau = k + W0(-k exp(-k)), k = 1 + beta (docs/numerics.md), polished by two Newton
    steps on the residual written with expm1: near beta -> 0 the Lambert-W argument
    approaches the branch point -1/e, where W0 alone loses digits.
    """
    from scipy.special import lambertw   # (here: scipy.special costs 0.15 s to import)

    beta = np.asarray(beta, dtype=float)
    k = 1.0 + beta
    tau = k + np.real(lambertw(-k * np.exp(-k), 0))
    for _ in range(2):
        residual = tau + k * np.expm1(-tau)
        slope = 1.0 - k * np.exp(-tau)
        tau = tau - residual / slope
    return tau


def flight_time(w, drag):
    """t_f, the duration of a jump with vertical take-off velocity w (A6)."""
    return scaled_flight_time(drag * np.asarray(w, dtype=float)) / drag


def apex_time(w, drag):
    """t_M = ln(1 + C_D w) / C_D, when the particle is highest (A4)."""
    return np.log1p(drag * np.asarray(w, dtype=float)) / drag


def jump_height(w, drag):
    """H = (C_D w - ln(1 + C_D w)) / C_D^2 (A5)."""
    beta = drag * np.asarray(w, dtype=float)
    return (beta - np.log1p(beta)) / drag**2


def vertical_velocity(t, w, drag):
    """xi_y(t) = ((1 + beta) exp(-C_D t) - 1) / C_D (A2, with xi_y(0) = w)."""
    s = drag * np.asarray(t, dtype=float)
    return ((1.0 + drag * w) * np.exp(-s) - 1.0) / drag


def height(t, w, drag):
    """y(t) = [(1 + beta)(1 - exp(-C_D t)) - C_D t] / C_D^2 (A3)."""
    s = drag * np.asarray(t, dtype=float)
    return (-(1.0 + drag * w) * np.expm1(-s) - s) / drag**2


def _p(s):
    """p(s) = 1 - (1 + s) exp(-s), the response of xi_x to the ascending part of U."""
    return -np.expm1(-s) - s * np.exp(-s)


def _q(s):
    """q(s) = s - 1 + exp(-s)."""
    return s + np.expm1(-s)


def shear_response(w, t, drag):
    """P(t) = [(1 + beta) p(C_D t) - q(C_D t)] / C_D^2.

    xi_x(t) = G P(t) + u0 exp(-C_D t) in the profile U = G y (A17): the velocity a
    particle gains from the shear G by time t.
    """
    s = drag * np.asarray(t, dtype=float)
    return ((1.0 + drag * w) * _p(s) - _q(s)) / drag**2


def horizontal_velocity(t, u0, w, shear, drag):
    """xi_x(t) in the linear profile U = shear * y, from xi_x(0) = u0 (A17)."""
    s = drag * np.asarray(t, dtype=float)
    return shear * shear_response(w, t, drag) + u0 * np.exp(-s)


def horizontal_position(t, u0, w, shear, drag):
    """x(t) in the linear profile U = shear * y, from x(0) = 0 (A19)."""
    s = drag * np.asarray(t, dtype=float)
    beta = drag * w
    ascending = (np.exp(-s) * (2.0 + s) + s - 2.0) * (1.0 + beta)
    drift = 0.5 * s * s - s - np.expm1(-s)
    return shear * (ascending - drift) / drag**3 - u0 * np.expm1(-s) / drag


def flight_time_derivative(w, drag):
    """d t_f / d w = (1 - E) / (1 - (1 + beta) E), from differentiating (A6)."""
    beta = drag * np.asarray(w, dtype=float)
    tau = scaled_flight_time(beta)
    return -np.expm1(-tau) / (1.0 - (1.0 + beta) * np.exp(-tau))


def shear_response_derivative(w, drag):
    """d P(t_f(w)) / d w at fixed drag, for the closed-form Jacobian (Appendix B)."""
    beta = drag * np.asarray(w, dtype=float)
    tau = scaled_flight_time(beta)
    dtau = drag * flight_time_derivative(w, drag)
    decay = np.exp(-tau)
    return (drag * _p(tau) + ((1.0 + beta) * tau * decay + np.expm1(-tau)) * dtau) / drag**2
