"""Numerical solution of the PT model (paper §2.1, eqs 2.1-2.11; docs/numerics.md).

For a vertical rebound velocity w = xi_y+(0) the vertical motion is exact (flight.py), and
with the exact impact angle the rebound laws fix both boundary velocities:
u0 = xi_x+(0) and u1 = xi_x-(0) (boundary_velocities). What remains is the horizontal
motion of the two branches coupled to the fluid, with the vertical flux Phi = c+ xi_y+ =
-c- xi_y- (2.9) as unknown:

    xi_y+- d xi_x+- / dy = C_D (U - xi_x+-)                    (2.1)
    (1 - c) dU/dy = St S,   S = Sh - s,   s = Phi (xi_x- - xi_x+)   (2.4, 2.7-2.9)
    c = Phi (1/xi_y+ - 1/xi_y-)

with xi_x+(0) = u0, xi_x-(0) = u1, U(0) = 0 and xi_x+(H) = xi_x-(H). Then M = Phi t_f,
Q = Phi L exactly.

Apex singularity: xi_y+- ~ +-sqrt(2 (H - y)). With y = H (1 - sigma^2) (sigma = 0 at the
apex, 1 at the bed) and xi_y+- = sigma z+-(sigma) / C_D, z+- smooth and non-zero, every
right-hand side is finite: d xi_x+-/d sigma = -2 H C_D^2 (U - xi_x+-) / z+-. z+- solves
phi(sigma z) = phi(beta) sigma^2 with phi(x) = x - ln(1 + x), the exact vertical motion
written as height below the apex.

The pole of 1/(1 - c): c ~ 1/sigma diverges at the apex (integrably in y), so 1 - c < 0 in
a layer of thickness ~ Phi below it. Only inside the factor 1/(1 - c) of (2.4), c is
replaced by the smooth cap c_max tanh(c / c_max) (`concentration_cap`); dm/dy = c is
untouched, so M = Phi t_f stays exact. The sensitivity of M and Q to c_max is reported.

Two independent methods: collocation (scipy.integrate.solve_bvp) of the velocities on the
sigma formulation, the positions by the scheme's quadrature; and shooting from the apex
(unknowns xi_x(H), U(H), Phi) with an adaptive 8th-order integrator and Newton's method.
The stability map is the jump map at fixed M, the fluid responding to a perturbed
trajectory (all particles perturbed alike): its Jacobian the derivative of the member's
own collocation solution, checked by central differences of re-solves.

The code is split by job: model.py (geometry, right-hand sides, the member type),
member.py (collocation, quadrature of the positions, shooting), jump_map.py (stability of a
member), family.py (continuation, fold, stability map) and numeric_studies.py; this module
is their public interface.
"""
from __future__ import annotations

from ..params import NumericOptions  # noqa: F401 (part of this API)
from .family import (NumericFamily, cap_sensitivity, family_stability,  # noqa: F401
                     member_at_hold_up, numeric_family)
from .jump_map import (flight_map_member, implicit_jacobian, jacobian_discrepancy,  # noqa: F401
                       jump_map_numeric, member_jacobian, numeric_jacobian,
                       rebound_jacobian_exact)
from .member import (DIVERGING_NODES, DIVERGING_RATIO, DIVERGING_RUNS, VELOCITIES,  # noqa: F401
                     MeshDiverges, family_quantities, initial_mesh, member_quantities,
                     profiles, shoot_member, solve_member, with_positions)
from .model import (STATUS_FLAGS, STATUS_NEGATIVE_FLUX, STATUS_UNPHYSICAL, Geometry,  # noqa: F401
                    MemberSolution, apex_coordinates, boundary_velocities, rhs, rhs_jacobian,
                    rhs_rebound_vy_derivative)
from .analytic import STATUS_CONVERGED, STATUS_FAILED, STATUS_NO_TRANSPORT  # noqa: F401
from .numeric_studies import convergence_study, extreme_cases, perturbed  # noqa: F401
