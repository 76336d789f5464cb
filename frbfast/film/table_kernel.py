"""Compiled interpolation of the packed film tables (filled in by the tables issue)."""

from numba import njit

from . import exact


@njit(cache=True)
def integrals(tmeta, tdata, eps, alpha, lam, out):
    """Table interpolation of the five integrals; returns (max g, min g)."""
    return exact.integrals(eps, alpha, lam, out)
