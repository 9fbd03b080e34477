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


def law_curves(law: ReboundLaw, angles_deg) -> dict:
    """e(theta) and e_y(theta) of a law at the given impact angles (degrees), for figures."""
    s = np.sin(np.radians(np.asarray(angles_deg, float)))
    return {"e": restitution(law, s), "e_y": vertical_restitution(law, s)}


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


def _design(sin_e, sin_y):
    """Rows of the constrained linear model in p = (a, b, a_y), b_y = a_y - a + b:
    e = a - b s;  e_y = a_y / sqrt(s) - b_y = a - b + a_y (1/sqrt(s) - 1)."""
    sin_e, sin_y = np.asarray(sin_e, float), np.asarray(sin_y, float)
    rows_e = np.stack([np.ones_like(sin_e), -sin_e, np.zeros_like(sin_e)], -1)
    rows_y = np.stack([np.ones_like(sin_y), -np.ones_like(sin_y), 1 / np.sqrt(sin_y) - 1], -1)
    return np.concatenate([rows_e, rows_y])


def fit_rebound_law(sin_theta, e, e_err, e_y, e_y_err) -> dict:
    """Weighted least-squares fit of e = a - b sin(theta) and e_y = a_y/sqrt(sin(theta)) - b_y
    under a - b = a_y - b_y (the laws agree at 90 deg). The model is linear in (a, b, a_y),
    so the fit is exact linear algebra.

    Arrays are per angle, shape (n,). Returns a, b, a_y, b_y, their standard errors from the
    weighted covariance (statistical errors of the means only), chi2 per degree of freedom,
    and the normalised residuals (data - law) / error of e and e_y.
    """
    sin_theta = np.asarray(sin_theta, float)
    design = _design(sin_theta, sin_theta)
    data = np.concatenate([np.asarray(e, float), np.asarray(e_y, float)])
    sigma = np.concatenate([np.asarray(e_err, float), np.asarray(e_y_err, float)])
    weight = 1.0 / sigma
    coef, *_ = np.linalg.lstsq(design * weight[:, None], data * weight, rcond=None)
    cov = np.linalg.inv((design * weight[:, None]).T @ (design * weight[:, None]))
    transform = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [-1, 1, 1]], float)  # -> b_y
    full = transform @ coef
    full_cov = transform @ cov @ transform.T
    residual = (data - design @ coef) / sigma
    dof = max(data.size - 3, 1)
    n = sin_theta.size
    return {
        "a": full[0], "b": full[1], "a_y": full[2], "b_y": full[3],
        "a_err": np.sqrt(full_cov[0, 0]), "b_err": np.sqrt(full_cov[1, 1]),
        "a_y_err": np.sqrt(full_cov[2, 2]), "b_y_err": np.sqrt(full_cov[3, 3]),
        "chi2_per_dof": float(residual @ residual / dof),
        "e_residual": residual[:n], "e_y_residual": residual[n:],
    }
