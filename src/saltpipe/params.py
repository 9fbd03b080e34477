"""Frozen parameter sets shared by the solvers.

All quantities are dimensionless (paper §2): lengths in d, velocities in sqrt(g' d),
times in sqrt(d / g'), with g' = g (rho_p - rho_f) / rho_p the reduced gravity.
Solvers take these dataclasses, never config dictionaries or paths.
"""
from __future__ import annotations

from dataclasses import dataclass

#: Drag coefficient times St: C_D = 18 / St (Stokes drag per unit particle mass).
STOKES_DRAG_FACTOR = 18.0


@dataclass(frozen=True)
class Flow:
    """The shearing flow of one case.

    St : fall Stokes number (inverse dimensionless fluid viscosity), > 0.
    Sh : Shields number, the dimensionless fluid shear stress far from the bed, > 0.
    """

    St: float
    Sh: float

    def __post_init__(self):
        for name in ("St", "Sh"):
            value = getattr(self, name)
            if not value > 0:
                raise ValueError(f"Flow.{name} = {value!r}: must be a positive number")

    @property
    def drag(self) -> float:
        """C_D = 18 / St, the linear drag coefficient per unit particle mass."""
        return STOKES_DRAG_FACTOR / self.St


@dataclass(frozen=True)
class ReboundLaw:
    """Mean rebound of a sphere on the rigid bumpy bed (paper eqs 2.10-2.11).

    e   = a - b sin(theta)               (ratio of rebound to impact speed)
    e_y = a_y / sqrt(sin(theta)) - b_y   (ratio of vertical velocities)

    with theta the impact angle. At theta = 90 deg both ratios coincide, so
    a - b = a_y - b_y (checked to 1e-9, relative).
    """

    a: float
    b: float
    a_y: float
    b_y: float
    source: str = "paper"

    def __post_init__(self):
        if not self.a_y > 0:
            raise ValueError(f"ReboundLaw.a_y = {self.a_y!r}: must be positive")
        gap = (self.a - self.b) - (self.a_y - self.b_y)
        if abs(gap) > 1e-9 * max(1.0, abs(self.a - self.b)):
            raise ValueError(
                f"ReboundLaw: a - b = {self.a - self.b!r} differs from a_y - b_y = "
                f"{self.a_y - self.b_y!r}; the laws must agree at theta = 90 deg"
            )


#: The coefficients fitted in the paper (§3, first paragraph).
PAPER_REBOUND_LAW = ReboundLaw(a=0.86, b=0.1, a_y=1.44, b_y=0.68, source="paper")


@dataclass(frozen=True)
class AnalyticFamilyOptions:
    """Numerical options of the analytical PT family.

    members          : number of family members, both ends and the fold included.
    spacing          : "cosine" clusters members towards both ends (where M -> 0 and
                       log-scaled axes need resolution), "uniform" spaces them evenly in w.
    jacobian_fd_step : relative step of the central finite differences of the jump map.
    """

    members: int = 400
    spacing: str = "cosine"
    jacobian_fd_step: float = 1e-6

    def __post_init__(self):
        if self.members < 5:
            raise ValueError(f"members = {self.members!r}: at least 5 are needed")
        if self.spacing not in ("cosine", "uniform"):
            raise ValueError(f"spacing = {self.spacing!r}: allowed are 'cosine', 'uniform'")
        if not 0 < self.jacobian_fd_step < 1e-2:
            raise ValueError(
                f"jacobian_fd_step = {self.jacobian_fd_step!r}: must lie in (0, 1e-2)"
            )


@dataclass(frozen=True)
class ContactLaw:
    """Contact model of Table 1, in units of m (mass of a unit-diameter sphere), d and g'.

    k_n: normal stiffness; gamma_n, gamma_t: normal and tangential damping; mu: friction.
    friction_bound: "positive" bounds the friction by mu max(f_n, 0) (the default: no
    friction while the dashpot pulls), "absolute" by mu |f_n| (LAMMPS's gran/hooke).
    """

    k_n: float = 1e7
    gamma_n: float = 181.8
    gamma_t: float = 181.8
    mu: float = 0.5
    friction_bound: str = "positive"

    def __post_init__(self):
        if not self.k_n > 0:
            raise ValueError(f"ContactLaw.k_n = {self.k_n!r}: must be positive")
        for name in ("gamma_n", "gamma_t", "mu"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"ContactLaw.{name} = {getattr(self, name)!r}: must be >= 0")
        if self.friction_bound not in ("positive", "absolute"):
            raise ValueError(f"ContactLaw.friction_bound = {self.friction_bound!r}: allowed "
                             f"are 'positive', 'absolute'")

    def kernel_array(self):
        """The law as the numba kernels take it (dem.contact.law_array)."""
        from .dem.contact import law_array

        return law_array(self.k_n, self.gamma_n, self.gamma_t, self.mu, self.friction_bound)


@dataclass(frozen=True)
class ShotOptions:
    """Numerics of the impact-shot experiment.

    steps_per_contact : n_c, the time step is dt = t_c / n_c with t_c the duration of a
                        normal contact against an immobile bed sphere.
    max_contact_steps : a shot still in contact after this many steps (a sphere trapped or
                        resting between bed spheres) ends with a status.
    clearance         : height above the bed's reach at which a shot starts [d].
    """

    steps_per_contact: int = 50
    max_contact_steps: int = 100_000
    clearance: float = 0.01

    def __post_init__(self):
        if self.steps_per_contact < 4:
            raise ValueError(f"steps_per_contact = {self.steps_per_contact!r}: at least 4")
        if self.max_contact_steps < 10 * self.steps_per_contact:
            raise ValueError(f"max_contact_steps = {self.max_contact_steps!r}: at least "
                             f"10 x steps_per_contact")
