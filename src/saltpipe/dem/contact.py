"""Linear spring-dashpot contact with regularised Coulomb friction (paper §2.3, Table 1).

Dimensionless: forces in m g', stiffness in m g'/d, damping in m sqrt(g'/d), with m the
mass of a sphere of diameter 1. For a pair with unit normal n (pointing from the partner to
the sphere), overlap delta > 0, normal relative velocity v_n = v_rel . n and tangential
slip velocity v_t at the contact point:

    f_n = k_n delta - gamma_n v_n                         (delta' = -v_n)
    f_t = -min(mu max(f_n, 0), gamma_t |v_t|) sign(v_t)

The contact lasts while delta > 0, so the dashpot may pull (f_n < 0) briefly at its end;
friction is bounded by mu max(f_n, 0) so that it never acts then (ERRATA).
For that law, a contact of reduced mass m_eff lasts t_c = pi / omega_d with
omega_d = sqrt(k_n/m_eff - (gamma_n / 2 m_eff)^2), and the normal restitution is
e_n = exp(-pi zeta / sqrt(1 - zeta^2)), zeta = gamma_n / (2 sqrt(k_n m_eff)).
"""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def pair_force(delta, v_n, v_t, k_n, gamma_n, gamma_t, mu):
    """Normal and tangential force magnitudes (f_n along n, f_t along t) of one contact."""
    f_n = k_n * delta - gamma_n * v_n
    bound = mu * max(f_n, 0.0)
    viscous = gamma_t * abs(v_t)
    f_t = min(bound, viscous)
    if v_t > 0.0:
        f_t = -f_t
    elif v_t == 0.0:
        f_t = 0.0
    return f_n, f_t


def damping_ratio(k_n: float, gamma_n: float, m_eff: float) -> float:
    """zeta = gamma_n / (2 sqrt(k_n m_eff))."""
    return gamma_n / (2.0 * math.sqrt(k_n * m_eff))


def normal_restitution(k_n: float, gamma_n: float, m_eff: float) -> float:
    """e_n = exp(-pi zeta / sqrt(1 - zeta^2)) of the linear spring-dashpot."""
    zeta = damping_ratio(k_n, gamma_n, m_eff)
    if zeta >= 1.0:
        return 0.0
    return math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta * zeta))


def contact_time(k_n: float, gamma_n: float, m_eff: float) -> float:
    """t_c = pi / omega_d, the duration of a normal contact of reduced mass m_eff."""
    omega_sq = k_n / m_eff - (gamma_n / (2.0 * m_eff)) ** 2
    if omega_sq <= 0.0:
        raise ValueError(f"overdamped contact: gamma_n = {gamma_n:g} >= 2 sqrt(k_n m_eff)")
    return math.pi / math.sqrt(omega_sq)


def damping_for_restitution(e_n: float, k_n: float, m_eff: float) -> float:
    """gamma_n that gives the normal restitution e_n (inverse of normal_restitution)."""
    log_e = math.log(e_n)
    zeta = -log_e / math.sqrt(math.pi**2 + log_e**2)
    return 2.0 * zeta * math.sqrt(k_n * m_eff)
