"""Uniform cubic B-splines with not-a-knot ends: node values to coefficients and back, and the node
weights of the interpolant at one coordinate (the tables' interpolant; used by both table builders
and by the finite table's loader).

On n nodes x = 0, 1, ..., n-1 the spline is s(x) = sum_{k=0}^{n+1} c_k B(x - k + 1), B the uniform
cubic B-spline, so that s(j) = (c_j + 4 c_{j+1} + c_{j+2}) / 6 at node j; the two extra conditions
are not-a-knot (the fourth difference of the coefficients vanishes next to each end: s is one cubic
over the first two and over the last two cells). See de Boor, A Practical Guide to Splines
(Springer, revised edition 2001), chapter IV, for the not-a-knot condition.
"""

from __future__ import annotations

import numpy as np

from . import table_kernel


def _collocation(n):
    """(n, n+2) matrix taking coefficients to the spline's values at its n nodes."""
    B = np.zeros((n, n + 2))
    for j in range(n):
        B[j, j : j + 3] = [1 / 6, 4 / 6, 1 / 6]
    return B


def notaknot_inverse(n):
    """(n+2, n) matrix taking node values to uniform cubic B-spline coefficients (not-a-knot)."""
    A = np.zeros((n + 2, n + 2))
    A[:n] = _collocation(n)
    A[n, 0:5] = [1, -4, 6, -4, 1]
    A[n + 1, n - 3 : n + 2] = [1, -4, 6, -4, 1]
    rhs = np.zeros((n + 2, n))
    rhs[:n, :n] = np.eye(n)
    return np.linalg.solve(A, rhs)


def _along(M, c, ax):
    return np.moveaxis(np.tensordot(M, np.moveaxis(c, ax, 0), axes=(1, 0)), 0, ax)


def coefficients(values, axes=None):
    """B-spline coefficients of node values along the given axes (all by default): each axis of n
    nodes becomes n + 2 coefficients."""
    c = values
    for ax in range(values.ndim) if axes is None else axes:
        c = _along(notaknot_inverse(values.shape[ax]), c, ax)
    return c


def node_values(coef, axes=None):
    """The spline's values at its nodes from its coefficients (the inverse of :func:`coefficients`
    along the given axes, all by default): s(j) = (c_j + 4 c_{j+1} + c_{j+2}) / 6."""
    v = coef
    for ax in range(coef.ndim) if axes is None else axes:
        v = _along(_collocation(coef.shape[ax] - 2), v, ax)
    return v


def node_weights(x, n):
    """Weights w (n,) with s(x) = sum_j w_j s(j) for the not-a-knot interpolating spline through n
    nodes, at coordinate x in [0, n-1] (the spline is linear in its node values): the basis weights
    of x's cell (:func:`frbfast.film.table_kernel.spline_basis`, the kernels' own) times the coefficients'
    dependence on the node values."""
    i, w0, w1, w2, w3, *_ = table_kernel.spline_basis(x, n)
    return np.array([w0, w1, w2, w3]) @ notaknot_inverse(n)[i : i + 4]
