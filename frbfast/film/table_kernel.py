"""Compiled interpolation of the film tables (uniform cubic B-splines, C2, with derivatives).

Axes (see :mod:`frbfast.builders.film_tables`, which builds them):

    theta = arccos(eps)    log(theta + theta0) uniform, theta in [arccos(eps_top), pi/2]: the gamma-form
                           integrals are analytic in theta at eps -> 1, with features of width
                           ~theta there, hence the denser nodes
    a = |alpha|            uniform on [0, pi]; alpha < 0 by the symmetry g(-psi; alpha) = g(psi; -alpha)
    w = log(u) + kappa u   uniform on [w(u_min), w(1)], u = lambda / lambda*, lambda* = max g the onset

The lambda axis is logarithmic at small u (run-up states sit at u ~ 1e-6 .. 1e-2, and near
eps -> 1 the integrals change by tens of percent between u = 1e-9 and 1e-6 because g spans many
decades around the film) and nearly uniform near the onset u = 1. Below u_min the integrals
follow their small-lambda asymptote Q0 + u (A log(1/u) + B) (boundary layers at the ends of
the cavitated arc), with Q0 the closed form at lambda = 0 and A, B matched to the table's
value and slope at u_min (C1).

Tables hold the bounded gamma-form integrals T = (-s^5 G_n, -s^4 G_t, s J, K_n, -s K_t),
s = sqrt(1 - eps^2), and (2-D) the angle gamma_max(theta, a) of max H. The onset is then exact
to second order: lambda* = H(gamma_max) / s^6 (H is stationary there), and its derivatives
follow from the envelope theorem, d lambda*/d eps = (dH/d eps)(gamma_max) / s^6 + 6 eps lambda* / s^2.
The peak-pressure factor uses the same table: gamma_min(alpha) = gamma_max(alpha + pi), so
min g at a is H(-gamma_max(pi - a)) / s^6.

Outside the tabulated range (eps > eps_top) the exact solver is used (documented fallback);
lambda = 0 (thesis rule) and lambda >= lambda* (no cavitation) use the closed forms. One more
fallback: where a second local maximum of g makes a second cavitation bubble appear at
u2 < 1 (squeeze-dominated states, |alpha| small, eps > 0.5), the shear integral has a kink at
u = u2 that no smooth interpolant resolves. The builder measures the table against the exact
solver cell by cell and stores, per (theta, a, w) cell, whether the table misses its tolerance
there; in such cells the exact solver is used ("validity map").

Packed layout: ``tmeta`` = [version, n_theta, n_a, n_w, theta_min, theta_max, u_min, kappa,
eps_top, offset_aux, offset_main, theta0, offset_flag, then the axis constants of
:func:`derived_meta`]; ``tdata`` = B-spline coefficients, aux
(n_theta+2, n_a+2) then main (n_theta+2, n_a+2, n_w+2, 5), then the validity map
(n_theta-1, n_a-1, n_w-1) of 0 (table) / 1 (exact), C order.
"""

import math

import numpy as np
from numba import njit

from ..stack import stack_empty
from . import exact
from .exact import N_INTEGRALS

(M_VERSION, M_NTH, M_NA, M_NT, M_THMIN, M_THMAX, M_UMIN, M_KAPPA, M_EPSTOP, M_OFFAUX, M_OFFMAIN, M_TH0, M_OFFFLAG) = range(13)
# derived at load time (not stored): log(theta_min + theta0), 1 / (theta node spacing in that log),
# 1 / (a node spacing), w(u_min), 1 / (w node spacing)
M_X0TH, M_INV_HTH, M_INV_HA, M_WMIN, M_INV_HW = range(13, 18)
N_META = 18
LAYOUT_VERSION = 3.0


def derived_meta(meta):
    """Fill the axis constants M_X0TH .. M_INV_HW of a packed ``meta`` from its stored entries
    (computed once at load instead of per evaluation)."""
    x0 = math.log(meta[M_THMIN] + meta[M_TH0])
    meta[M_X0TH] = x0
    meta[M_INV_HTH] = (meta[M_NTH] - 1) / (math.log(meta[M_THMAX] + meta[M_TH0]) - x0)
    meta[M_INV_HA] = (meta[M_NA] - 1) / math.pi
    wmin = math.log(meta[M_UMIN]) + meta[M_KAPPA] * meta[M_UMIN]
    meta[M_WMIN] = wmin
    meta[M_INV_HW] = (meta[M_NT] - 1) / (meta[M_KAPPA] - wmin)
    return meta


@njit(cache=True, fastmath=False, inline="always")
def w_of_u(u, kappa):
    """The lambda-axis coordinate w = log(u) + kappa u and dw/du."""
    return math.log(u) + kappa * u, 1.0 / u + kappa


@njit(cache=True, fastmath=False, inline="always")
def theta_coord(tmeta, th):
    """Computational theta coordinate x in [0, n_theta - 1] and dx/dtheta."""
    ih = tmeta[M_INV_HTH]
    return (math.log(th + tmeta[M_TH0]) - tmeta[M_X0TH]) * ih, ih / (th + tmeta[M_TH0])


@njit(cache=True, fastmath=False, inline="always")
def a_coord(tmeta, a):
    """Computational |alpha| coordinate in [0, n_a - 1] and its derivative."""
    ih = tmeta[M_INV_HA]
    return a * ih, ih


@njit(cache=True, fastmath=False, inline="always")
def w_coord(tmeta, w):
    """Computational w coordinate in [0, n_w - 1] and its derivative."""
    ih = tmeta[M_INV_HW]
    return (w - tmeta[M_WMIN]) * ih, ih


@njit(cache=True, fastmath=False)
def flagged(tmeta, tdata, th, a, u):
    """True where the validity map sends (theta, a, u) to the exact solver."""
    uu = max(u, tmeta[M_UMIN])
    return _flag_at(
        tmeta, tdata, theta_coord(tmeta, th)[0], a_coord(tmeta, a)[0], w_coord(tmeta, w_of_u(uu, tmeta[M_KAPPA])[0])[0]
    )


@njit(cache=True, fastmath=False, inline="always")
def _u(i):
    """An array index as uint64: numba then skips the negative-index wrap-around test it emits
    for signed indices. Only for indices known to be >= 0 (measured: benchmarks/RESULTS.md,
    "History of measurements")."""
    return np.uint64(i)


@njit(cache=True, fastmath=False)
def spline_basis(x, n):
    """Cell index and cubic B-spline weights (value, d/dx) at computational coordinate x in [0, n-1].
    The index is x truncated, then clamped to the cells: the same index as floor(x) clamped (they
    differ only for x < 0, which both clamp to 0), without the call to a floor function."""
    i = int(x)
    if i < 0:
        i = 0
    elif i > n - 2:
        i = n - 2
    t = x - i
    u = 1.0 - t
    t2 = t * t
    w0 = u * u * u / 6.0
    w1 = (3.0 * t2 * t - 6.0 * t2 + 4.0) / 6.0
    w2 = (-3.0 * t2 * t + 3.0 * t2 + 3.0 * t + 1.0) / 6.0
    w3 = t2 * t / 6.0
    d0 = -0.5 * u * u
    d1 = 1.5 * t2 - 2.0 * t
    d2 = -1.5 * t2 + t + 0.5
    d3 = 0.5 * t2
    return i, w0, w1, w2, w3, d0, d1, d2, d3


@njit(cache=True, fastmath=False, inline="always")
def _gamma_max(tmeta, tdata, bth, ba):
    """Bicubic gamma_max (rad) from the spline bases (:func:`spline_basis`) of the computational
    coordinates of theta and a (which the main table's cell shares: computed once)."""
    na = int(tmeta[M_NA])
    i, a0, a1, a2, a3, _, _, _, _ = bth
    j, b0, b1, b2, b3, _, _, _, _ = ba
    off = int(tmeta[M_OFFAUX])
    stride = na + 2
    wa = (a0, a1, a2, a3)
    wb = (b0, b1, b2, b3)
    v = 0.0
    for p in range(4):
        base = _u(off + (i + p) * stride + j)
        v += wa[p] * (
            wb[0] * tdata[base] + wb[1] * tdata[base + _u(1)] + wb[2] * tdata[base + _u(2)] + wb[3] * tdata[base + _u(3)]
        )
    return v


@njit(cache=True, fastmath=False)
def _H_and_partials(gam, eps, s, ca, sa):
    """H(gamma) = N D^2 and its partial derivatives in eps and in alpha (at fixed gamma);
    ca, sa = cos(a), sin(a)."""
    c = math.cos(gam)
    sn = math.sin(gam)
    N = ca * (c - eps) + s * sa * sn
    D = 1.0 - eps * c
    dN_de = -ca - (eps / s) * sa * sn
    dN_da = -sa * (c - eps) + s * ca * sn
    H = N * D * D
    dH_de = dN_de * D * D - 2.0 * N * D * c
    dH_da = dN_da * D * D
    return H, dH_de, dH_da


@njit(cache=True, fastmath=False)
def _main_cell(tmeta, bth, ba, xw):
    """Where the main table's 4 x 4 x 4 coefficient block at (bth, ba, xw) starts, its strides
    in theta and a, and the B-spline weights (value and d/dx) along each axis (bth, ba: the
    spline bases of theta's and a's computational coordinates; xw: w's coordinate)."""
    na = int(tmeta[M_NA])
    nt = int(tmeta[M_NT])
    i, x0, x1, x2, x3, dx0, dx1, dx2, dx3 = bth
    j, y0, y1, y2, y3, dy0, dy1, dy2, dy3 = ba
    k, z0, z1, z2, z3, dz0, dz1, dz2, dz3 = spline_basis(xw, nt)
    sa = (nt + 2) * N_INTEGRALS
    sth = (na + 2) * sa
    first = int(tmeta[M_OFFMAIN]) + i * sth + j * sa + k * N_INTEGRALS
    return (
        first,
        sth,
        sa,
        (x0, x1, x2, x3),
        (y0, y1, y2, y3),
        (z0, z1, z2, z3),
        (dx0, dx1, dx2, dx3),
        (dy0, dy1, dy2, dy3),
        (dz0, dz1, dz2, dz3),
    )


N_PAIR_COEFFS = 4 * N_INTEGRALS  # coefficients of one (theta, a) node pair: 4 w nodes x 5 quantities
N_PAIR_SUMS_GRAD = 3 * N_PAIR_COEFFS


@njit(cache=True, fastmath=False, inline="always")
def pair_sums(tdata, first, sth, sa, wx, wy, acc, n):
    """acc[j] = sum over the 4 x 4 (theta, a) node pairs (p, r) of wx[p] wy[r] c[p, r, j], for
    the n contiguous coefficients j (third-axis node, quantity) of each pair: N_PAIR_COEFFS here,
    the finite table's own count in :mod:`frbfast.film.finite_kernel`.

    The loop over j is outermost and its body (the 16 pairs, unrolled) has no dependence between
    j's: LLVM's loop vectoriser turns it into SIMD arithmetic on 4 or 8 j's at once (numba
    leaves LLVM's SLP vectoriser off, so the same sums written as 20 scalar accumulators stay
    scalar)."""
    for j in range(n):
        s = 0.0
        for p in range(4):
            for r in range(4):
                s += (wx[p] * wy[r]) * tdata[_u(first + p * sth + r * sa + j)]
        acc[j] = s


@njit(cache=True, fastmath=False, inline="always")
def pair_sums_grad(tdata, first, sth, sa, wx, wy, dwx, dwy, acc, n):
    """:func:`pair_sums` with the weights wx wy (into acc[0:n]), dwx wy (acc[n:2n]) and
    wx dwy (acc[2n:3n]) in one pass over the coefficients."""
    for j in range(n):
        s = sx = sy = 0.0
        for p in range(4):
            for r in range(4):
                c = tdata[_u(first + p * sth + r * sa + j)]
                s += (wx[p] * wy[r]) * c
                sx += (dwx[p] * wy[r]) * c
                sy += (wx[p] * dwy[r]) * c
        acc[j] = s
        acc[n + j] = sx
        acc[2 * n + j] = sy


@njit(cache=True, fastmath=False)
def _w_contract(acc, o, wz):
    """The 5 quantities sum_m wz[m] acc[o + 5 m + q] (the w axis contracted last)."""
    z0, z1, z2, z3 = wz
    return (
        z0 * acc[o] + z1 * acc[o + 5] + z2 * acc[o + 10] + z3 * acc[o + 15],
        z0 * acc[o + 1] + z1 * acc[o + 6] + z2 * acc[o + 11] + z3 * acc[o + 16],
        z0 * acc[o + 2] + z1 * acc[o + 7] + z2 * acc[o + 12] + z3 * acc[o + 17],
        z0 * acc[o + 3] + z1 * acc[o + 8] + z2 * acc[o + 13] + z3 * acc[o + 18],
        z0 * acc[o + 4] + z1 * acc[o + 9] + z2 * acc[o + 14] + z3 * acc[o + 19],
    )


@njit(cache=True, fastmath=False, inline="always")
def _tricubic_grad(tmeta, tdata, bth, ba, xw):
    """Main table at the spline bases bth, ba of theta and a and at w's computational coordinate xw.

    Returns a 20-tuple: the 5 values, then their derivatives in xth, in xa and in xw (5 each).
    The (theta, a) axes are contracted first (:func:`pair_sums_grad`, vectorised, into 60
    accumulators on the stack: no allocation), then the w axis, so the values are bit-identical
    to :func:`_tricubic_values` (faster than contracting w first in scalar registers: see
    benchmarks/RESULTS.md, "History of measurements")."""
    first, sth, sa, wx, wy, wz, dwx, dwy, dwz = _main_cell(tmeta, bth, ba, xw)
    acc = stack_empty(N_PAIR_SUMS_GRAD)
    pair_sums_grad(tdata, first, sth, sa, wx, wy, dwx, dwy, acc, N_PAIR_COEFFS)
    return (
        _w_contract(acc, int(0), wz)
        + _w_contract(acc, int(N_PAIR_COEFFS), wz)
        + _w_contract(acc, int(2 * N_PAIR_COEFFS), wz)
        + _w_contract(acc, int(0), dwz)
    )


@njit(cache=True, fastmath=False, inline="always")
def _tricubic_values(tmeta, tdata, bth, ba, xw):
    """The 5 values of the main table at (bth, ba, xw), as :func:`_tricubic_grad` without
    gradients: the 20 contiguous coefficients (4 w nodes x 5 quantities) of each (theta, a) node
    pair summed with weight wx wy first (:func:`pair_sums`), then the w weights applied."""
    first, sth, sa, wx, wy, wz, _, _, _ = _main_cell(tmeta, bth, ba, xw)
    acc = stack_empty(N_PAIR_COEFFS)
    pair_sums(tdata, first, sth, sa, wx, wy, acc, N_PAIR_COEFFS)
    return _w_contract(acc, int(0), wz)


@njit(cache=True, fastmath=False, inline="always")
def _flag_at(tmeta, tdata, xth, xa, xw):
    """Validity-map entry of the cell holding computational coordinates (xth, xa, xw)."""
    na = int(tmeta[M_NA])
    nw = int(tmeta[M_NT])
    i = min(max(int(xth), 0), int(tmeta[M_NTH]) - 2)
    j = min(max(int(xa), 0), na - 2)
    k = min(max(int(xw), 0), nw - 2)
    return tdata[int(tmeta[M_OFFFLAG]) + (i * (na - 1) + j) * (nw - 1) + k] != 0.0


@njit(cache=True, fastmath=False)
def integrals_grad(tmeta, tdata, eps, alpha, lam, out, dout, want_grad, use_flags=True):
    """Table evaluation of the five integrals (and, if want_grad, d/d(eps, alpha, lambda) into
    dout (5, 3)). Returns (max g, min g, exact_cell): the first two as
    :func:`frbfast.film.exact.integrals`; exact_cell is True where the exact solver is the
    reference answer here (eps > eps_top, or a cell the validity map flags).

    use_flags=False serves the cells that the validity map sends to the exact solver from the
    spline too (values and derivatives a little less accurate there: the Newton iteration's
    Jacobian uses this; a caller that needs the values too recomputes them where exact_cell)."""
    return integrals_core(
        tmeta, tdata, eps, alpha, math.cos(alpha), math.sin(alpha), lam, out, dout, bool(want_grad), bool(use_flags), bool(True)
    )


@njit(cache=True, fastmath=False)
def integrals_cs(tmeta, tdata, eps, alpha, ca, sa, lam, out, want_gmin):
    """:func:`integrals` with cos(alpha), sin(alpha) given (ca, sa); min g only if want_gmin
    (NaN otherwise)."""
    gmax, gmin, _ = integrals_core(
        tmeta,
        tdata,
        eps,
        alpha,
        ca,
        sa,
        lam,
        out,
        out[None, :],  # dout unused
        bool(False),
        bool(True),
        bool(want_gmin),
    )
    return gmax, gmin


@njit(cache=True, fastmath=False)
def integrals_core(tmeta, tdata, eps, alpha, cos_alpha, sin_alpha, lam, out, dout, want_grad, use_flags, want_gmin):
    """:func:`integrals_grad` with cos(alpha), sin(alpha) given, and min g (the peak-pressure
    factor: one more bicubic look-up and its trigonometry) only if want_gmin (NaN otherwise)."""
    if eps > tmeta[M_EPSTOP]:
        gmax, gmin = exact.integrals(eps, alpha, lam, out)
        if want_grad:
            exact.integrals_grad_fd(eps, alpha, lam, dout)
        return gmax, gmin, True
    sgn = 1.0
    a = alpha
    if a < 0.0:
        a = -a
        sgn = -1.0
    s = math.sqrt((1.0 - eps) * (1.0 + eps))
    th = math.acos(eps)
    s6 = s**6
    xth, dxth = theta_coord(tmeta, th)
    xa, dxa = a_coord(tmeta, a)
    ca = cos_alpha  # cos |alpha| = cos alpha, sin |alpha| = |sin alpha|
    sa = abs(sin_alpha)
    bth = spline_basis(xth, int(tmeta[M_NTH]))
    ba = spline_basis(xa, int(tmeta[M_NA]))
    gm = _gamma_max(tmeta, tdata, bth, ba)
    hmax, dh_de, dh_da = _H_and_partials(gm, eps, s, ca, sa)
    gmin = np.nan
    if want_gmin:
        gmx = -_gamma_max(tmeta, tdata, bth, spline_basis(a_coord(tmeta, math.pi - a)[0], int(tmeta[M_NA])))
        gmin = _H_and_partials(gmx, eps, s, ca, sa)[0] / s6
    lam_star = hmax / s6
    if lam >= lam_star:
        exact.full_film_cs(eps, cos_alpha, sin_alpha, out)
        if want_grad:
            exact.full_film_grad_cs(eps, cos_alpha, sin_alpha, s, dout)
        return lam_star, gmin, False
    if lam <= 0.0 and not want_grad:
        exact.half_film(eps, alpha, out)
        return lam_star, gmin, False
    u = lam / lam_star if lam > 0.0 else 0.0
    umin = tmeta[M_UMIN]
    kappa = tmeta[M_KAPPA]
    w, dw_du = w_of_u(max(u, umin), kappa)
    xw, dxw = w_coord(tmeta, w)
    exact_cell = _flag_at(tmeta, tdata, xth, xa, xw)
    if use_flags and exact_cell:
        exact.integrals(eps, alpha, lam, out)
        if want_grad:
            exact.integrals_grad_fd(eps, alpha, lam, dout)
        return lam_star, gmin, True
    small = u < umin
    scale = (-1.0 / s**5, -sgn / s**4, 1.0 / s, sgn, -1.0 / s)
    if not small and not want_grad:
        v = _tricubic_values(tmeta, tdata, bth, ba, xw)
        for q in range(N_INTEGRALS):
            out[q] = scale[q] * v[q]
        return lam_star, gmin, exact_cell
    r = _tricubic_grad(tmeta, tdata, bth, ba, xw)
    big_l = lu = 0.0
    if small:
        exact.half_film(eps, alpha, out)  # Q0: read below, quantity by quantity, before out[q] is set
        big_l = -math.log(umin)
        lu = -math.log(u) if u > 0.0 else 0.0
    dlam_de = dlam_da = du_dl = du_de = du_da = dth_de = 0.0
    dscale = (0.0, 0.0, 0.0, 0.0, 0.0)
    if want_grad:
        # chain rule: theta(eps), u(eps, alpha, lambda) via lambda*(eps, alpha)
        dlam_de = dh_de / s6 + 6.0 * eps * lam_star / (s * s)
        dlam_da = dh_da / s6
        du_dl = 1.0 / lam_star
        du_de = -u * dlam_de / lam_star
        du_da = -u * dlam_da / lam_star
        dth_de = -1.0 / s
        dscale = (-5.0 * eps / s**7, -4.0 * sgn * eps / s**6, eps / s**3, 0.0, -eps / s**3)
    for q in range(N_INTEGRALS):
        val = r[q]
        g_th = r[5 + q] * dxth
        g_a = r[10 + q] * dxa
        g_u = r[15 + q] * dxw * dw_du
        if small:
            # small-lambda asymptote Q0 + u (A log(1/u) + B), matched at u_min (value and slope)
            q0 = out[q] / scale[q]
            dq = val - q0
            A = dq / umin - g_u
            B = dq / umin - A * big_l
            if u > 0.0:
                val = q0 + u * (A * lu + B)
                g_u = A * lu + B - A
                out[q] = scale[q] * val
            else:
                val = q0  # out[q] is Q0 already
                g_u = 0.0  # d/d lambda is log-infinite at lambda = 0; unused there
        else:
            out[q] = scale[q] * val
        if want_grad:
            T_e = g_th * dth_de + g_u * du_de
            T_a = g_a + g_u * du_da
            T_l = g_u * du_dl
            dout[q, 0] = scale[q] * T_e + dscale[q] * val
            # d/d alpha = sgn * d/da (odd quantities carry another sgn in their scale)
            dout[q, 1] = scale[q] * T_a * sgn
            dout[q, 2] = scale[q] * T_l
    return lam_star, gmin, exact_cell


@njit(cache=True, fastmath=False)
def integrals(tmeta, tdata, eps, alpha, lam, out):
    """Table interpolation of the five integrals; returns (max g, min g)."""
    return integrals_cs(tmeta, tdata, eps, alpha, math.cos(alpha), math.sin(alpha), lam, out, bool(True))
