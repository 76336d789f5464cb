"""The dimensionless integrals of one film by its method's kernel, chosen when numba compiles the
caller: a film method known at compile time (a model's functions hold it as a constant) compiles
that method's kernel alone, so a short-film run never compiles the finite table's kernel or the
rectangle rule; a method known only at run time (a call from Python) compiles every kernel and
chooses by its value. The kernels: :mod:`frbfast.film.exact` (closed forms), :mod:`frbfast.film.table_kernel`
(the short film's table), :mod:`frbfast.film.finite_kernel` (the finite film's table) and
:mod:`frbfast.film.rectangle` (the thesis's rectangle rule).
"""

import math

import numpy as np
from numba import types
from numba.extending import overload

from ..stack import stack_empty
from . import exact, finite_kernel, rectangle, sealed, table_kernel
from .layout import (
    METHOD_EXACT,
    METHOD_FINITE,
    METHOD_RECTANGLE,
    METHOD_RECTANGLE_FC,
    METHOD_TABLE,
    P_C,
    P_FOFF,
    P_L,
    P_MU,
    P_NRECT,
    P_SEAL,
)


def integrals_of(method, fp, tmeta, tdata, eps, alpha, ca, sa, lam, cph, sph, out, want_gmin):
    """The five integrals of one film by the film ``method`` (one of the METHOD_* codes, as packed in
    fp[P_METHOD]); returns (max g, min g). Compiled code only: a compile-time constant method compiles
    its own kernel alone, a run-time one every kernel (:func:`_integrals_of`)."""
    raise NotImplementedError("integrals_of is compiled code: call it from a numba function")


def _literal_method(method):
    """The METHOD_* code a compile-time ``method`` argument carries, or None where it is not a
    literal integer (a run-time method: the implementations that choose by its value)."""
    return method.literal_value if isinstance(method, types.IntegerLiteral) else None


@overload(integrals_of, prefer_literal=True, jit_options={"fastmath": False})
def _integrals_of(method, fp, tmeta, tdata, eps, alpha, ca, sa, lam, cph, sph, out, want_gmin):
    """The kernel of one method only where the method is a compile-time constant: a short-film run
    never compiles the finite or the rectangle kernel, a finite one never the rectangle rule."""
    m = _literal_method(method)
    if m in (METHOD_RECTANGLE, METHOD_RECTANGLE_FC):
        flux_continuous = m == METHOD_RECTANGLE_FC

        def rect(method, fp, tmeta, tdata, eps, alpha, ca, sa, lam, cph, sph, out, want_gmin):
            # sealed ends: sigma > 0 (the flux-continuous profile is refused with them)
            sigma = sealed.seal_sigma(fp[P_C], fp[P_L], fp[P_MU], fp[P_SEAL]) if fp[P_SEAL] > 0.0 else 0.0
            return rectangle.integrals(eps, alpha, lam, math.atan2(sph, cph), int(fp[P_NRECT]), out, flux_continuous, sigma)

        return rect
    if m == METHOD_TABLE:

        def table(method, fp, tmeta, tdata, eps, alpha, ca, sa, lam, cph, sph, out, want_gmin):
            return table_kernel.integrals_cs(tmeta, tdata, eps, alpha, ca, sa, lam, out, bool(want_gmin))

        return table
    if m == METHOD_FINITE:  # the short table only for min g (the peak), where it is wanted
        # want_grad a constant (False here, True in table_integrals_of): the finite kernel compiled for a
        # run-time flag took 8 times as long per call where no derivatives are wanted (a right-hand side's)
        def finite(method, fp, tmeta, tdata, eps, alpha, ca, sa, lam, cph, sph, out, want_gmin):
            gmin = table_kernel.integrals_cs(tmeta, tdata, eps, alpha, ca, sa, lam, out, bool(True))[1] if want_gmin else np.nan
            return finite_kernel.integrals(tdata, int(fp[P_FOFF]), eps, alpha, ca, sa, lam, out, stack_empty((1, 3)), False, gmin)

        return finite
    if m == METHOD_EXACT:

        def exact_(method, fp, tmeta, tdata, eps, alpha, ca, sa, lam, cph, sph, out, want_gmin):
            if fp[P_SEAL] > 0.0:  # sealed ends: frbfast.film.sealed
                return sealed.integrals(eps, alpha, lam, sealed.seal_sigma(fp[P_C], fp[P_L], fp[P_MU], fp[P_SEAL]), out)
            return exact.integrals(eps, alpha, lam, out)

        return exact_
    if isinstance(method, types.Integer):
        return _any_method
    return None


def _any_method(method, fp, tmeta, tdata, eps, alpha, ca, sa, lam, cph, sph, out, want_gmin):
    """:func:`integrals_of` for a method known only at run time (a call from Python): every method's
    implementation above, chosen by its value (each called with its code as a constant)."""
    if method == METHOD_RECTANGLE:
        return integrals_of(METHOD_RECTANGLE, fp, tmeta, tdata, eps, alpha, ca, sa, lam, cph, sph, out, want_gmin)
    if method == METHOD_RECTANGLE_FC:
        return integrals_of(METHOD_RECTANGLE_FC, fp, tmeta, tdata, eps, alpha, ca, sa, lam, cph, sph, out, want_gmin)
    if method == METHOD_TABLE:
        return integrals_of(METHOD_TABLE, fp, tmeta, tdata, eps, alpha, ca, sa, lam, cph, sph, out, want_gmin)
    if method == METHOD_FINITE:
        return integrals_of(METHOD_FINITE, fp, tmeta, tdata, eps, alpha, ca, sa, lam, cph, sph, out, want_gmin)
    return integrals_of(METHOD_EXACT, fp, tmeta, tdata, eps, alpha, ca, sa, lam, cph, sph, out, want_gmin)


def table_integrals_of(method, fp, o, tmeta, tdata, eps, alpha, ca, sa, lam, I, dI):
    """A table method's integrals and their derivatives in (eps, alpha, lambda) into I, dI (the short
    table's B-spline or the finite table's); returns whether the short table's validity map sends the
    state to the exact solver. ``method`` a METHOD_* code (a compile-time constant compiles its own
    kernel alone); for a method without a table nothing is computed (False). Compiled code only
    (:func:`_table_integrals_of`)."""
    raise NotImplementedError("table_integrals_of is compiled code: call it from a numba function")


@overload(table_integrals_of, prefer_literal=True, jit_options={"fastmath": False})
def _table_integrals_of(method, fp, o, tmeta, tdata, eps, alpha, ca, sa, lam, I, dI):
    m = _literal_method(method)
    if m == METHOD_FINITE:

        def finite(method, fp, o, tmeta, tdata, eps, alpha, ca, sa, lam, I, dI):
            finite_kernel.integrals(tdata, int(fp[o + P_FOFF]), eps, alpha, ca, sa, lam, I, dI, True, np.nan)
            return False

        return finite
    if m == METHOD_TABLE:

        def table(method, fp, o, tmeta, tdata, eps, alpha, ca, sa, lam, I, dI):
            return table_kernel.integrals_core(
                tmeta, tdata, eps, alpha, ca, sa, lam, I, dI, bool(True), bool(False), bool(False)
            )[2]

        return table
    if m is not None:

        def none(method, fp, o, tmeta, tdata, eps, alpha, ca, sa, lam, I, dI):
            return False

        return none
    if isinstance(method, types.Integer):

        def any_method(method, fp, o, tmeta, tdata, eps, alpha, ca, sa, lam, I, dI):
            if method == METHOD_FINITE:
                return table_integrals_of(METHOD_FINITE, fp, o, tmeta, tdata, eps, alpha, ca, sa, lam, I, dI)
            if method == METHOD_TABLE:
                return table_integrals_of(METHOD_TABLE, fp, o, tmeta, tdata, eps, alpha, ca, sa, lam, I, dI)
            return False

        return any_method
    return None
