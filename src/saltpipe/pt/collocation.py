"""Derivatives of a collocation solution with respect to the data of its problem.

scipy.integrate.solve_bvp discretises y' = f(x, y, theta) on a mesh x_0 < ... < x_N by the
three-stage Lobatto IIIA scheme (fourth order): on each interval, h = x_{i+1} - x_i,

    y_mid = (y_i + y_{i+1}) / 2 - h (f_{i+1} - f_i) / 8
    r_i   = y_{i+1} - y_i - h (f_i + 4 f(x_i + h/2, y_mid) + f_{i+1}) / 6 = 0

with the boundary conditions bc(y_0, y_N, theta) = 0. At a converged solution the
derivative of the discrete solution with respect to theta follows from one linear solve,
the implicit-function theorem on (r, bc):

    (d(r, bc)/dY) dY/dtheta = -d(r, bc)/dtheta

It approximates the derivative of the exact solution to the scheme's order on the mesh the
solver built, with no step to choose and no re-solve: the stability Jacobian of a periodic
trajectory costs one sparse LU instead of four non-linear solves (pt.numeric).
"""
from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.linalg import splu


def midpoints(x, y, f):
    """The scheme's interval midpoints x_i + h/2 and states y_mid, from the nodes' f."""
    h = np.diff(x)
    return x[:-1] + 0.5 * h, 0.5 * (y[:, 1:] + y[:, :-1]) - 0.125 * h * (f[:, 1:] - f[:, :-1])


def solution_sensitivity(x, jac, jac_mid, dpar, dpar_mid, bc_a, bc_b, bc_par):
    """dY/dtheta of the discrete solution, shape (n, q, N + 1).

    x (N + 1,) the mesh; jac (n, n, N + 1) df/dy at the nodes and jac_mid (n, n, N) at the
    midpoints (at y_mid); dpar (n, q, N + 1) and dpar_mid (n, q, N) df/dtheta there; bc_a,
    bc_b (n, n) the derivatives of the n boundary residuals with respect to y_0 and y_N,
    bc_par (n, q) with respect to theta.
    """
    n, m = jac.shape[0], x.size
    h = np.diff(x)
    eye = np.eye(n)[:, :, None]
    # d r_i / d y_i and d r_i / d y_{i+1}, (n, n, N): the midpoint's f depends on both ends
    jm_left = np.einsum("ijk,jlk->ilk", jac_mid, 0.5 * eye + 0.125 * h * jac[:, :, :-1])
    jm_right = np.einsum("ijk,jlk->ilk", jac_mid, 0.5 * eye - 0.125 * h * jac[:, :, 1:])
    left = -eye - h / 6.0 * (jac[:, :, :-1] + 4.0 * jm_left)
    right = eye - h / 6.0 * (jac[:, :, 1:] + 4.0 * jm_right)
    # d r_i / d theta, (n, q, N)
    shift = np.einsum("ijk,jlk->ilk", jac_mid, -0.125 * h * (dpar[:, :, 1:] - dpar[:, :, :-1]))
    rhs_col = h / 6.0 * (dpar[:, :, :-1] + dpar[:, :, 1:] + 4.0 * (dpar_mid + shift))

    # rows: interval i's residual component a at i n + a, then the n boundary rows;
    # columns: node j's component b at j n + b
    a, b, i = np.meshgrid(np.arange(n), np.arange(n), np.arange(m - 1), indexing="ij")
    rows = [(i * n + a).ravel(), (i * n + a).ravel()]
    cols = [(i * n + b).ravel(), ((i + 1) * n + b).ravel()]
    vals = [left.ravel(), right.ravel()]
    ba, bb = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    last = (m - 1) * n
    rows += [(last + ba).ravel(), (last + ba).ravel()]
    cols += [bb.ravel(), (last + bb).ravel()]
    vals += [np.asarray(bc_a, float).ravel(), np.asarray(bc_b, float).ravel()]
    size = m * n
    matrix = coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                        shape=(size, size)).tocsc()
    q = dpar.shape[1]
    # -d(r, bc)/dtheta: d r_i/d theta = -rhs_col
    rhs = np.empty((size, q))
    rhs[:last] = rhs_col.transpose(2, 0, 1).reshape(last, q)
    rhs[last:] = -np.asarray(bc_par, float)
    dy = splu(matrix).solve(rhs)
    return dy.reshape(m, n, q).transpose(1, 2, 0)
