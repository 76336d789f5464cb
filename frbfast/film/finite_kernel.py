"""Compiled evaluation of the finite-length film from its table.

The finite table (:mod:`frbfast.builders.finite_tables`; docs/frb-model.md section 9) gives, per state,

    G_f = s^-4 T_G,  J_f = s^-1 T_J,  K_f = s^-1 T_K,  peak_f = R_peak peak_s     (lambda < lambda*_f)
    G_f = s^-4 T_G,full,  J_f, K_f = the full-film closed forms                    (lambda >= lambda*_f)

with G = G_n + i G_t, K = K_n + i K_t, s = sqrt(1 - eps^2), T tabulated scaled values, R_peak the
peak's tabulated ratio to the short film's at the same (eps, alpha) (peak_s = -min g, which the
caller passes in: it does not depend on lambda), lambda*_f the finite film's cavitation onset and
v = sqrt(lambda / lambda*_f) the table's lambda axis, its nodes uniform in a coordinate y
(:func:`v_coordinate`: the map and its parameters are H_VMAP, H_VA .. H_VD). Im T_G (G_t) and
Re T_K (K_n) are odd in alpha, the rest even. Above the table's eps_top the tabulated values are
held at their eps_top values. Nothing of the short film's table but its min g is needed, and that only where the peak is
wanted (output points; the equations of motion need no peak).

A film's section of the packed table (one per film: the table's L/D axis is contracted at the film's
L/D when the case is packed, :mod:`frbfast.film.finite_tables`) starts at an offset into ``tdata``: a
header (H_*), the aux coefficients (n_theta+2, n_a+2, 3) and the main coefficients
(n_theta+2, n_a+2, n_v+2, 6), C order, uniform cubic B-splines (:func:`table_kernel.spline_basis`).
"""

import math

import numpy as np
from numba import njit

from ..stack import stack_empty
from . import exact, table_kernel
from .exact import IDX_GN, IDX_GT, IDX_J, IDX_KN, IDX_KT

(H_NTH, H_NA, H_NV, H_X0TH, H_INV_HTH, H_TH0, H_THMIN, H_INV_HA, H_PG, H_PK, H_PJ, H_VMAP, H_VA, H_VB, H_VC, H_VD) = range(16)
N_HEADER = 16
V_ASINH, V_QUADRATIC = 0, 1  # the v axis's node maps (finite_format.V_MAPS; v_coordinate)
N_AUX = 3
N_MAIN = 6
RE_G, IM_G, S_J, RE_K, IM_K, R_PEAK = range(6)  # main entries (G, J, K: scaled values; peak: ratio)


def section_size(n_theta, n_a, n_v):
    """Length of one film's section in the packed table."""
    return N_HEADER + (n_theta + 2) * (n_a + 2) * (N_AUX + (n_v + 2) * N_MAIN)


@njit(cache=True, fastmath=False, inline="always")
def _aux(tdata, off, xth, xa, val, dx, da):
    """Bicubic aux values and their derivatives in the computational coordinates (xth, xa)."""
    nth = int(tdata[off + H_NTH])
    na = int(tdata[off + H_NA])
    i, x0, x1, x2, x3, e0, e1, e2, e3 = table_kernel.spline_basis(xth, nth)
    j, y0, y1, y2, y3, f0, f1, f2, f3 = table_kernel.spline_basis(xa, na)
    wx = (x0, x1, x2, x3)
    wy = (y0, y1, y2, y3)
    dwx = (e0, e1, e2, e3)
    dwy = (f0, f1, f2, f3)
    base = off + N_HEADER
    for q in range(N_AUX):
        val[q] = 0.0
        dx[q] = 0.0
        da[q] = 0.0
    for p in range(4):
        for r in range(4):
            k = base + ((i + p) * (na + 2) + j + r) * N_AUX
            for q in range(N_AUX):
                c = tdata[k + q]
                val[q] += wx[p] * wy[r] * c
                dx[q] += dwx[p] * wy[r] * c
                da[q] += wx[p] * dwy[r] * c


@njit(cache=True, fastmath=False, inline="always")
def _main_cell(tdata, off, xth, xa, xv):
    """Where the main coefficients of the cell holding (xth, xa, xv) start (index of its first
    (theta, a) node pair's first v node), the strides between (theta, a) node pairs in a and in
    theta, and the B-spline weights (value, d/dx) along each axis."""
    nth = int(tdata[off + H_NTH])
    na = int(tdata[off + H_NA])
    nv = int(tdata[off + H_NV])
    i, x0, x1, x2, x3, e0, e1, e2, e3 = table_kernel.spline_basis(xth, nth)
    j, y0, y1, y2, y3, f0, f1, f2, f3 = table_kernel.spline_basis(xa, na)
    k, z0, z1, z2, z3, g0, g1, g2, g3 = table_kernel.spline_basis(xv, nv)
    base = off + N_HEADER + (nth + 2) * (na + 2) * N_AUX + ((i * (na + 2) + j) * (nv + 2) + k) * N_MAIN
    return (
        base,
        (nv + 2) * N_MAIN,
        (na + 2) * (nv + 2) * N_MAIN,
        (x0, x1, x2, x3),
        (y0, y1, y2, y3),
        (z0, z1, z2, z3),
        (e0, e1, e2, e3),
        (f0, f1, f2, f3),
        (g0, g1, g2, g3),
    )


N_PAIR = 4 * N_MAIN  # contiguous coefficients of one (theta, a) node pair: 4 v nodes x 6 entries
N_PAIR_GRAD = 3 * N_PAIR


@njit(cache=True, fastmath=False)
def _v_contract(acc, o, wz, val):
    """val[q] = sum_m wz[m] acc[o + 6 m + q]: the v axis contracted last."""
    z0, z1, z2, z3 = wz
    for q in range(N_MAIN):
        val[q] = z0 * acc[o + q] + z1 * acc[o + N_MAIN + q] + z2 * acc[o + 2 * N_MAIN + q] + z3 * acc[o + 3 * N_MAIN + q]


@njit(cache=True, fastmath=False, inline="always")
def _main_values(tdata, off, xth, xa, xv, val):
    """Tricubic main values at (xth, xa, xv) (what a right-hand side needs: no derivatives): the
    (theta, a) axes contracted first (:func:`table_kernel.pair_sums`, vectorised), then v."""
    base, sa, sth, wx, wy, wz, _, _, _ = _main_cell(tdata, off, xth, xa, xv)
    acc = stack_empty(N_PAIR)
    table_kernel.pair_sums(tdata, base, sth, sa, wx, wy, acc, N_PAIR)
    _v_contract(acc, int(0), wz, val)


@njit(cache=True, fastmath=False, inline="always")
def _main(tdata, off, xth, xa, xv, val, dx, da, dv):
    """Tricubic main values and their derivatives in (xth, xa, xv), the values bit-identical to
    :func:`_main_values`'s (the same sums in the same order)."""
    base, sa, sth, wx, wy, wz, dwx, dwy, dwz = _main_cell(tdata, off, xth, xa, xv)
    acc = stack_empty(N_PAIR_GRAD)
    table_kernel.pair_sums_grad(tdata, base, sth, sa, wx, wy, dwx, dwy, acc, N_PAIR)
    _v_contract(acc, int(0), wz, val)
    _v_contract(acc, int(N_PAIR), wz, dx)
    _v_contract(acc, int(2 * N_PAIR), wz, da)
    _v_contract(acc, int(0), dwz, dv)


@njit(cache=True, fastmath=False)
def v_coordinate(v, kind, a, b, c, d):
    """(y, dy/dv): the table's uniform v-node coordinate y in [0, 1] at v in [0, 1), for the map
    ``kind`` with its parameters (a, b, c, d) (:meth:`frbfast.film.finite_format.FiniteGrid.v_map_parameters`;
    the builder places the nodes where y = k / (n_v - 1): :func:`frbfast.film.finite_format.v_nodes`).

    V_ASINH (builder version 4), scales a = c0 at v = 0 and b = c1 at v = 1, c = N =
    asinh(1 / c0) + asinh(1 / c1), d = asinh(1 / c1) (the division by N as the shipped table's build did it,
    so that its nodes come back bit for bit):
        y = [asinh(v / c0) + asinh((v - 1) / c1) + asinh(1 / c1)] / N,
        dy/dv = [1 / sqrt(c0^2 + v^2) + 1 / sqrt(c1^2 + (1 - v)^2)] / N:
    nodes about geometric in v from c0 up and in 1 - v from c1 up (the force rises from lambda = 0
    over v of order lambda*_f^(-1/2), which spans decades across the table, and leaves the onset
    about like (1 - v) / log(1 / (1 - v)): docs/frb-model.md section 9), dy/dv at most about 1 / (c0 N).
    V_QUADRATIC (builder versions 2 and 3), slope a at v = 0 (b, c, d unused): v = a y + (1 - a) y^2, so
        y = 2 v / (a + sqrt(a^2 + 4 (1 - a) v)) (free of cancellation; y = v exactly at a = 1),
        dy/dv = 1 / (a + 2 (1 - a) y).
    """
    if kind == V_ASINH:
        w = 1.0 - v
        y = (math.asinh(v / a) - math.asinh(w / b) + d) / c
        return y, (1.0 / math.sqrt(a * a + v * v) + 1.0 / math.sqrt(b * b + w * w)) / c
    y = 2.0 * v / (a + math.sqrt(a * a + 4.0 * (1.0 - a) * v))
    return y, 1.0 / (a + 2.0 * (1.0 - a) * y)


@njit(cache=True, fastmath=False)
def integrals(tdata, off, eps, alpha, ca, sa, lam, I, dI, want_grad, gmin_short):
    """The finite film's five integrals into I (5) (and, if want_grad, their d/d(eps, alpha, lambda)
    into dI (5, 3)) at (eps, alpha, lambda), from the section at ``off``; ca, sa = cos(alpha),
    sin(alpha); gmin_short the short film's min g at (eps, alpha) (NaN if the peak is not wanted).
    Returns (lambda*_f, min g of the finite film's peak: R_peak * gmin_short), the two numbers the
    peak and lowest pressures need (see the module docstring)."""
    s = math.sqrt((1.0 - eps) * (1.0 + eps))
    th = math.acos(min(eps, 1.0))
    dth_de = -1.0 / s if s > 0.0 else 0.0
    if th < tdata[off + H_THMIN]:
        th = tdata[off + H_THMIN]
        dth_de = 0.0
    th0 = tdata[off + H_TH0]
    inv_hth = tdata[off + H_INV_HTH]
    xth = (math.log(th + th0) - tdata[off + H_X0TH]) * inv_hth
    dxth_de = inv_hth / (th + th0) * dth_de
    sg = 1.0 if alpha >= 0.0 else -1.0
    inv_ha = tdata[off + H_INV_HA]
    xa = abs(alpha) * inv_ha
    dxa_dal = sg * inv_ha
    av = stack_empty(N_AUX)
    ax = stack_empty(N_AUX)
    aa = stack_empty(N_AUX)
    _aux(tdata, off, xth, xa, av, ax, aa)
    lam_f = math.exp(av[0])
    dL_de = ax[0] * dxth_de
    dL_da = aa[0] * dxa_dal
    full = not lam < lam_f
    nv = tdata[off + H_NV]
    if full:
        xv = nv - 1.0
        v = 1.0
    else:
        v = math.sqrt(lam / lam_f)
        y, dy_dv = v_coordinate(
            v, int(tdata[off + H_VMAP]), tdata[off + H_VA], tdata[off + H_VB], tdata[off + H_VC], tdata[off + H_VD]
        )
        xv = y * (nv - 1.0)
    mv = stack_empty(N_MAIN)
    mx = stack_empty(N_MAIN)
    ma = stack_empty(N_MAIN)
    mvv = stack_empty(N_MAIN)
    gmin_f = np.nan
    if want_grad and not full:
        _main(tdata, off, xth, xa, xv, mv, mx, ma, mvv)
        gmin_f = mv[R_PEAK] * gmin_short
    elif not full or not math.isnan(gmin_short):  # a full film reads the main table only for its peak
        _main_values(tdata, off, xth, xa, xv, mv)
        for q in range(N_MAIN):
            mx[q] = ma[q] = mvv[q] = 0.0
        gmin_f = mv[R_PEAK] * gmin_short
    # the tabulated values and their derivatives in (eps, alpha, lambda): R[q], dR[q][0..2]
    R = stack_empty(N_MAIN)
    dR = stack_empty((N_MAIN, 3))
    if full:
        R[RE_G], R[IM_G] = av[1], sg * av[2]
        dR[RE_G, 0], dR[RE_G, 1], dR[RE_G, 2] = ax[1] * dxth_de, aa[1] * dxa_dal, 0.0
        dR[IM_G, 0], dR[IM_G, 1], dR[IM_G, 2] = sg * ax[2] * dxth_de, sg * aa[2] * dxa_dal, 0.0
        exact.full_film_cs(eps, ca, sa, I)
        if want_grad:
            exact.full_film_grad_cs(eps, ca, sa, s, dI)
        _scaled(I, dI, int(IDX_GN), R, dR, int(RE_G), tdata[off + H_PG], eps, s, want_grad)
        _scaled(I, dI, int(IDX_GT), R, dR, int(IM_G), tdata[off + H_PG], eps, s, want_grad)
        return lam_f, gmin_f
    hv = (nv - 1.0) * dy_dv  # d xv / d v
    dv_dlam = 0.5 / (v * lam_f) if v > 0.0 else 0.0
    for q in range(N_MAIN):
        sq = sg if (q == IM_G or q == RE_K) else 1.0  # odd in alpha: G_t, and K_n (K is held as its value)
        tv = mvv[q] * hv  # d R / d v
        R[q] = sq * mv[q]
        dR[q, 0] = sq * (mx[q] * dxth_de - tv * 0.5 * v * dL_de)
        dR[q, 1] = sq * (ma[q] * dxa_dal - tv * 0.5 * v * dL_da)
        dR[q, 2] = sq * tv * dv_dlam
    for k, r, h in ((IDX_GN, RE_G, H_PG), (IDX_GT, IM_G, H_PG), (IDX_KN, RE_K, H_PK), (IDX_KT, IM_K, H_PK), (IDX_J, S_J, H_PJ)):
        _scaled(I, dI, k, R, dR, r, tdata[off + h], eps, s, want_grad)
    return lam_f, gmin_f


@njit(cache=True, fastmath=False)
def _scaled(I, dI, k, R, dR, r, power, eps, s, want_grad):
    """I[k] = s^-power R[r]: a quantity the table holds as its scaled value, with d/d(eps, alpha,
    lambda) into dI[k] if want_grad (d s^-p / d eps = p eps s^-(p+2))."""
    n = int(power)  # the tables' powers are whole numbers: no pow() call
    sp = 1.0
    for _ in range(n):
        sp *= s
    sp = 1.0 / sp if n == power else s**-power
    I[k] = sp * R[r]
    if want_grad:
        for j in range(3):
            dI[k, j] = sp * dR[r, j]
        dI[k, 0] += power * eps * sp / (s * s) * R[r]
