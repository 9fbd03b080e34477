"""Rebound laws of a sphere on the rigid bumpy bed (paper eqs 2.10-2.11, Appendix B).

The laws relate the mean rebound velocity xi+(0) to the impact velocity xi-(0):

    |xi+(0)|   = e   |xi-(0)|,   e   = a - b sin(theta)                 (2.10)
    xi_y+(0)   = -e_y xi_y-(0),  e_y = a_y / sqrt(sin(theta)) - b_y     (2.11)

theta being the impact angle, between the incident velocity and the horizontal.
Impact velocities point down (xi_y- < 0) and downstream (xi_x- > 0).

Two readings of sin(theta) are provided. The analytical PT model (Appendix A, B1) takes
sin(theta) ~ tan(theta) = -xi_y-/xi_x-, consistently with (A9)-(A10), so that each
Appendix-A solution is an exact fixed point of its jump map; the numerical PT model uses
the exact sin(theta) = -xi_y- / |xi-|.
"""
from __future__ import annotations

import numpy as np

from .params import ReboundLaw


def restitution(law: ReboundLaw, sin_theta):
    """e = a - b sin(theta): ratio of rebound to impact speed (2.10)."""
    return law.a - law.b * np.asarray(sin_theta)


def vertical_restitution(law: ReboundLaw, sin_theta):
    """e_y = a_y / sqrt(sin(theta)) - b_y: ratio of vertical velocities (2.11)."""
    return law.a_y / np.sqrt(np.asarray(sin_theta)) - law.b_y


def sin_impact_angle(law: ReboundLaw, e_y):
    """Inverse of (2.11): sin(theta) = (a_y / (e_y + b_y))^2 (A9).

    Values above 1 mean that no impact angle gives this e_y (e_y < a_y - b_y).
    """
    return (law.a_y / (np.asarray(e_y) + law.b_y)) ** 2


def rebound_velocity(law: ReboundLaw, impact_vx, impact_vy, small_angle: bool):
    """Mean rebound velocity (xi_x+(0), xi_y+(0)) from the impact velocity.

    Parameters
    ----------
    impact_vx, impact_vy : array_like
        Impact velocity components xi_x-(0) > 0 and xi_y-(0) < 0.
    small_angle : bool
        True: sin(theta) ~ tan(theta) = -xi_y-/xi_x- (the map (B1) of Appendix B).
        False: the exact sin(theta) = -xi_y- / |xi-(0)|.

    Returns
    -------
    rebound_vx, rebound_vy : ndarray
        NaN where the laws admit no rebound (e |xi-| < xi_y+, or xi_x- <= 0).
    """
    vx = np.asarray(impact_vx, dtype=float)
    vy = np.asarray(impact_vy, dtype=float)
    speed_sq = vx * vx + vy * vy
    with np.errstate(invalid="ignore", divide="ignore"):
        sin_theta = -vy / vx if small_angle else -vy / np.sqrt(speed_sq)
        sin_theta = np.where(vx > 0, sin_theta, np.nan)
        rebound_vy = -vertical_restitution(law, sin_theta) * vy
        rebound_sq = restitution(law, sin_theta) ** 2 * speed_sq - rebound_vy**2
        rebound_vx = np.sqrt(np.where(rebound_sq >= 0, rebound_sq, np.nan))
    return rebound_vx, rebound_vy


def rebound_jacobian_small_angle(law: ReboundLaw, impact_vx, impact_vy):
    """Closed-form Jacobian of the small-angle map (B1), eqs (B5)-(B8).

    Returns the matrix A = d(xi_x+, xi_y+)_{n+1} / d(xi_x-, xi_y-)_n with shape (..., 2, 2).
    """
    vx = np.asarray(impact_vx, dtype=float)
    vy = np.asarray(impact_vy, dtype=float)
    a, b, a_y, b_y = law.a, law.b, law.a_y, law.b_y
    root = np.sqrt(-vx * vy)                    # [-xi_x- xi_y-]^(1/2)
    e_lin = a + b * vy / vx                     # a + b xi_y-/xi_x-
    speed_sq = vx * vx + vy * vy
    vy_next = a_y * root + b_y * vy             # (B1), second line
    inv_vx_next = 0.5 / np.sqrt(e_lin**2 * speed_sq - vy_next**2)
    a11 = inv_vx_next * (
        -2 * b * vy / vx**2 * e_lin * speed_sq
        + 2 * vx * e_lin**2
        + vy_next * a_y / root * vy
    )
    a12 = inv_vx_next * (
        2 * b / vx * e_lin * speed_sq
        + 2 * vy * e_lin**2
        - 2 * vy_next * (-0.5 * a_y / root * vx + b_y)
    )
    a21 = -0.5 * a_y / root * vy
    a22 = -0.5 * a_y / root * vx + b_y
    return np.stack([np.stack([a11, a12], -1), np.stack([a21, a22], -1)], -2)
