"""Shared pieces of the compiled integrators: function types, norms, small dense LU solvers.

A model hands the integrator two compiled functions of these exact signatures (numba
first-class function types, so the integrator compiles and caches once for every model):

    rhs(t, y, p, tab, work, dydt)        dy/dt into dydt
    jac(t, y, f0, steps, p, tab, work, J) d(dydt)/dy into J (n x n); f0 = rhs at (t, y) and
                                         steps the suggested difference steps of y (a model
                                         without its own Jacobian passes any function of this
                                         type and use_jac = 0: the integrator differences rhs).
                                         A model whose jac also writes rhs at (t, y) into f0
                                         (a fused evaluation; f0 is then an output) says so
                                         with use_jac = 2
    monitor(t, y, p, tab, work, out)     out[:n_margin] margins that must stay > 0 (e.g. 1 - eps
                                         of each film); out[n_margin:] pairs (x, y) of direction
                                         indicators whose reversal marks a discontinuity of the
                                         right-hand side (e.g. the film's squeeze-wedge velocity)

with t a float, y, p, tab, work, dydt and out contiguous float64 arrays (p: packed model
parameters; tab: packed look-up tables or a placeholder; work: scratch space).
"""

import math

import numpy as np
from numba import njit, types

f64 = types.float64
arr = types.float64[::1]
RHS_SIG = types.void(f64, arr, arr, arr, arr, arr)
RHS_TYPE = types.FunctionType(RHS_SIG)
MONITOR_SIG = RHS_SIG
MONITOR_TYPE = types.FunctionType(MONITOR_SIG)
JAC_SIG = types.void(f64, arr, arr, arr, arr, arr, arr, types.float64[:, ::1])
JAC_TYPE = types.FunctionType(JAC_SIG)

# integrator statistics (int64 array)
(S_STEPS, S_ACCEPTED, S_REJECTED, S_FEV, S_JEV, S_LU, S_NEWTON_FAIL, S_JUMPS, S_STATUS, S_MARGIN_INDEX, S_JUMP_STEPS) = range(11)
N_STATS = 11
# status codes
ST_DONE, ST_BUFFER_FULL, ST_MAX_STEPS, ST_STEP_UNDERFLOW, ST_MARGIN, ST_NONFINITE = 0, 1, 2, -1, -2, -3


@njit(cache=True, fastmath=False)
def rms_norm(x, scale):
    """sqrt(mean((x / scale)^2))."""
    s = 0.0
    for i in range(x.size):
        v = x[i] / scale[i]
        s += v * v
    return math.sqrt(s / x.size)


@njit(cache=True, fastmath=False, inline="always")
def _pivot_size(v):
    """|Re v| + |Im v|: the pivot measure of LAPACK's complex getrf (izamax), no square root."""
    return abs(v.real) + abs(v.imag)


@njit(cache=True, fastmath=False)
def lu_factor(a, piv):
    """In-place LU with partial pivoting of a square matrix (real or complex); False if singular."""
    n = a.shape[0]
    for k in range(n):
        p = k
        best = _pivot_size(a[k, k])
        for i in range(k + 1, n):
            v = _pivot_size(a[i, k])
            if v > best:
                best = v
                p = i
        piv[k] = p
        if best == 0.0:
            return False
        if p != k:
            for j in range(n):
                tmp = a[k, j]
                a[k, j] = a[p, j]
                a[p, j] = tmp
        inv = 1.0 / a[k, k]
        rk = a[k]
        for i in range(k + 1, n):
            ri = a[i]
            ri[k] *= inv
            f = ri[k]
            if f != 0.0:
                # rows as 1-D views and an unsigned column index: no negative-index wrap-around
                # test per element (the elimination runs 1.4x faster on the 15 x 15 full-Newton matrix)
                for j in range(np.uint64(k + 1), np.uint64(n)):
                    ri[j] -= f * rk[j]
    return True


@njit(cache=True, fastmath=False)
def lu_solve(a, piv, b):
    """Solve in place with the factors of :func:`lu_factor`."""
    n = a.shape[0]
    for k in range(n):
        p = piv[k]
        if p != k:
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
    for i in range(n):
        ri = a[i]
        s = b[i]
        for j in range(np.uint64(i)):
            s -= ri[j] * b[j]
        b[i] = s
    for i in range(n - 1, -1, -1):
        ri = a[i]
        s = b[i]
        for j in range(np.uint64(i + 1), np.uint64(n)):
            s -= ri[j] * b[j]
        b[i] = s / ri[i]
