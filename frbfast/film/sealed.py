"""The short film with sealed ends: an end seal of leakage c_s at z = +-L/2 (docs/frb-model.md section 12).

An end seal passes a flow proportional to the pressure across it: per unit length of circumference
``q = c_s (p - p_a)`` at each edge (c_s in m^2/(Pa s); c_s -> infinity are the open ends of section 2). The
short film's axial flow at an edge is ``-h^3/(12 mu) dp/dz = -S L / 2`` whatever the end condition, S the
film's squeeze-wedge source (``h_t + wbar h_theta``), so the seal adds a pressure uniform across the width:

    p = p_a + (6 mu S / h^3) (z^2 - L^2/4) - S L / (2 c_s).

Dimensionless, with zeta = 2 z / L, P0, g and H = 1 + eps cos psi of section 3 (g H^3 = cos(psi - alpha)),

    (p - p_a) / P0 = -g (1 + kappa H^3 - zeta^2),    kappa = C^3 / (3 mu L c_s),

and with sigma = (3/2) kappa, q = kappa g H^3 = (2/3) sigma cos(psi - alpha), the profile clipped at the
cavitation margin -lambda (the short film's rule) gives at each psi the weight w = (3/4) int (p - p_a)/P0
dzeta of the pressure integrals and the full-film fraction f of the width:

    g + q <= lambda (full film):            w = -g - sigma cos(psi - alpha),                  f = 1
    q >= lambda (cavitated across):         w = -(3/2) lambda,                                 f = 0
    otherwise, zeta_c = sqrt(1 + (q - lambda) / g):   w = -g - sigma cos(psi - alpha) + g zeta_c^3,   f = 1 - zeta_c

and G_n, G_t, J, K_n, K_t as in :mod:`frbfast.film.exact`. Closed forms: lambda = 0 is the half film
(cavitated where g > 0, as with open ends) plus ``-sigma (pi/2) (cos alpha, sin alpha)`` in (G_n, G_t);
lambda above the largest g + q the full film plus ``-sigma pi (cos alpha, sin alpha)``. In between the
integrals are an adaptive Gauss-Legendre quadrature in psi between the break points g + q = lambda and
q = lambda (relative tolerance QUAD_TOL). For a centred circular orbit (amplitude e, whirl speed w) the seal
adds the tangential force ``pi e w L^2 R / (2 c_s)`` (full film), half that with a half film.

The seal's force is linear in the source with no 1/h^3 weight: a new dimensionless group (kappa), which the
film tables do not carry; sealed films are evaluated by this module (film method "exact") or the
rectangle rule.
"""

import math

import numpy as np
from numba import njit

from . import exact
from .exact import IDX_GN, IDX_GT, IDX_J, IDX_KN, IDX_KT, N_INTEGRALS
from .shape import TWO_PI

N_SAMPLES = 192  # samples of g + q around the circle when bracketing the break points
MAX_EXTREMA = 16  # refined extrema of g + q (it has a few)
QUAD_TOL = 1e-12  # relative tolerance of the adaptive quadrature
MAX_BREAKS = 64

_GL_X, _GL_W = np.polynomial.legendre.leggauss(10)


@njit(cache=True, fastmath=False)
def seal_sigma(C, L, mu, seal_resistance):
    """sigma = (3/2) kappa = C^3 / (2 mu L c_s) of a film, from its end-seal resistance 1 / c_s (Pa s/m^2)."""
    return C**3 * seal_resistance / (2.0 * mu * L)


@njit(cache=True, fastmath=False)
def weights(psi, eps, alpha, lam, sigma):
    """(w, f, g + q) at psi: the pressure weight, the full-film fraction and the mid-plane suction (module doc)."""
    cpa = math.cos(psi - alpha)
    one = 1.0 + eps * math.cos(psi)
    g = cpa / (one * one * one)
    q = (2.0 / 3.0) * sigma * cpa
    mid = g + q
    if mid <= lam:
        return -g - sigma * cpa, 1.0, mid
    if q >= lam:
        return -1.5 * lam, 0.0, mid
    zc = math.sqrt(1.0 + (q - lam) / g)
    return -g - sigma * cpa + g * zc * zc * zc, 1.0 - zc, mid


@njit(cache=True, fastmath=False)
def _mid(psi, eps, alpha, sigma):
    cpa = math.cos(psi - alpha)
    one = 1.0 + eps * math.cos(psi)
    return cpa / (one * one * one) + (2.0 / 3.0) * sigma * cpa


@njit(cache=True, fastmath=False)
def _golden(a, b, eps, alpha, sigma, sign):
    """(psi, value) of the extremum of sign * (g + q) on [a, b] (a maximum for sign = 1)."""
    r = 0.5 * (math.sqrt(5.0) - 1.0)
    x1 = b - r * (b - a)
    x2 = a + r * (b - a)
    f1 = sign * _mid(x1, eps, alpha, sigma)
    f2 = sign * _mid(x2, eps, alpha, sigma)
    for _ in range(80):
        if f1 > f2:
            b, x2, f2 = x2, x1, f1
            x1 = b - r * (b - a)
            f1 = sign * _mid(x1, eps, alpha, sigma)
        else:
            a, x1, f1 = x1, x2, f2
            x2 = a + r * (b - a)
            f2 = sign * _mid(x2, eps, alpha, sigma)
        if b - a < 1e-15:
            break
    x = 0.5 * (a + b)
    return x, _mid(x, eps, alpha, sigma)


@njit(cache=True, fastmath=False)
def _samples(eps, alpha, sigma, pts, vals):
    """g + q at N_SAMPLES angles and at each sampled local maximum and minimum refined, into pts, vals
    (angles in [0, 2 pi)); returns (n, max, min)."""
    dpsi = TWO_PI / N_SAMPLES
    for k in range(N_SAMPLES):
        pts[k] = k * dpsi
        vals[k] = _mid(k * dpsi, eps, alpha, sigma)
    n = N_SAMPLES
    hi, lo = -1e300, 1e300
    for k in range(N_SAMPLES):
        a, b = vals[k - 1], vals[(k + 1) % N_SAMPLES]
        for sign in (1.0, -1.0):
            if sign * vals[k] >= sign * a and sign * vals[k] >= sign * b and n < pts.size:
                x, v = _golden((k - 1) * dpsi, (k + 1) * dpsi, eps, alpha, sigma, sign)
                pts[n] = x % TWO_PI
                vals[n] = v
                n += 1
    for k in range(n):
        hi = max(hi, vals[k])
        lo = min(lo, vals[k])
    return n, hi, lo


@njit(cache=True, fastmath=False)
def extremes(eps, alpha, sigma):
    """(max, min) of g + q over the circle (sampled, then each sampled extremum refined)."""
    pts = np.empty(N_SAMPLES + 2 * MAX_EXTREMA)
    vals = np.empty(N_SAMPLES + 2 * MAX_EXTREMA)
    _, hi, lo = _samples(eps, alpha, sigma, pts, vals)
    return hi, lo


@njit(cache=True, fastmath=False)
def _bisect(a, b, fa, eps, alpha, lam, sigma):
    """Root of g + q - lambda in [a, b] (a sign change given, fa at a)."""
    for _ in range(200):
        m = 0.5 * (a + b)
        if m <= a or m >= b:
            break
        fm = _mid(m, eps, alpha, sigma) - lam
        if fm == 0.0:
            return m
        if (fm > 0.0) == (fa > 0.0):
            a, fa = m, fm
        else:
            b = m
    return 0.5 * (a + b)


@njit(cache=True, fastmath=False)
def _breaks(eps, alpha, lam, sigma, pts, vals, n):
    """The sorted break points in [0, 2 pi) from the samples pts, vals (n, :func:`_samples`): where
    g + q = lambda (the mid-plane cavitation boundary; the refined extrema among the samples, so that a
    narrow cavitated arc between two samples is not missed) and where q = lambda (the edges of the zone
    cavitated across)."""
    order = np.argsort(pts[:n])
    ps = pts[:n][order]
    vs = vals[:n][order] - lam
    out = np.empty(MAX_BREAKS)
    m = 0
    for i in range(n):
        j = (i + 1) % n
        b = ps[j] if j > 0 else ps[0] + TWO_PI
        if (vs[i] > 0.0) != (vs[j] > 0.0) and m < MAX_BREAKS - 2:
            out[m] = _bisect(ps[i], b, vs[i], eps, alpha, lam, sigma) % TWO_PI
            m += 1
    c = 1.5 * lam / sigma
    if c < 1.0:  # q = lambda: psi = alpha -+ acos(3 lambda / (2 sigma))
        d = math.acos(c)
        out[m] = (alpha - d) % TWO_PI
        out[m + 1] = (alpha + d) % TWO_PI
        m += 2
    return np.sort(out[:m])


@njit(cache=True, fastmath=False)
def _panel(t0, t1, a, b, eps, alpha, lam, sigma, res, ares):
    """Gauss-Legendre on the t-panel [t0, t1] of psi = (a + b)/2 - (b - a)/2 cos(pi t)."""
    for k in range(N_INTEGRALS):
        res[k] = 0.0
        ares[k] = 0.0
    hm = 0.5 * (b - a)
    mid = 0.5 * (a + b)
    ht = 0.5 * (t1 - t0)
    mt = 0.5 * (t1 + t0)
    for i in range(_GL_X.size):
        t = mt + ht * _GL_X[i]
        psi = mid - hm * math.cos(math.pi * t)
        jac = hm * math.pi * math.sin(math.pi * t) * ht * _GL_W[i]
        w, f, _ = weights(psi, eps, alpha, lam, sigma)
        one = 1.0 + eps * math.cos(psi)
        cp = math.cos(psi)
        sp = math.sin(psi)
        v0, v1, v2, v3, v4 = cp * w, sp * w, f / one, f * sp / one, -f * cp / one
        res[0] += jac * v0
        res[1] += jac * v1
        res[2] += jac * v2
        res[3] += jac * v3
        res[4] += jac * v4
        ares[0] += abs(jac * v0)
        ares[1] += abs(jac * v1)
        ares[2] += abs(jac * v2)
        ares[3] += abs(jac * v3)
        ares[4] += abs(jac * v4)


@njit(cache=True, fastmath=False, inline="always")
def _set_row(m, i, v):
    """m[i, :] = v by a loop (a row assignment would compile numba's shape-mismatch message)."""
    for k in range(v.size):
        m[i, k] = v[k]


@njit(cache=True, fastmath=False)
def _arc(a, b, eps, alpha, lam, sigma, out):
    """Adaptive quadrature of the five integrands over the psi arc [a, b]: panels halved until the halves
    agree with the whole to QUAD_TOL of the integrands' absolute integral (a panel's halves become its
    children's wholes, kept on the stack)."""
    st0 = np.empty(200)
    st1 = np.empty(200)
    stw = np.empty((200, N_INTEGRALS))
    whole = np.empty(N_INTEGRALS)
    aw = np.empty(N_INTEGRALS)
    left = np.empty(N_INTEGRALS)
    al = np.empty(N_INTEGRALS)
    right = np.empty(N_INTEGRALS)
    ar = np.empty(N_INTEGRALS)
    _panel(0.0, 1.0, a, b, eps, alpha, lam, sigma, whole, aw)
    scale = aw + 1e-300
    st0[0], st1[0] = 0.0, 1.0
    _set_row(stw, 0, whole)
    n = 1
    while n > 0:
        n -= 1
        t0, t1 = st0[n], st1[n]
        tm = 0.5 * (t0 + t1)
        _panel(t0, tm, a, b, eps, alpha, lam, sigma, left, al)
        _panel(tm, t1, a, b, eps, alpha, lam, sigma, right, ar)
        ok = True
        for k in range(N_INTEGRALS):
            if abs(left[k] + right[k] - stw[n, k]) > QUAD_TOL * scale[k] * max(t1 - t0, 1e-3):
                ok = False
                break
        if ok or n >= 196 or (t1 - t0) < 1e-12:
            for k in range(N_INTEGRALS):
                out[k] += left[k] + right[k]
        else:
            st0[n], st1[n] = tm, t1
            st0[n + 1], st1[n + 1] = t0, tm
            _set_row(stw, n, right)
            _set_row(stw, n + 1, left)
            n += 2


@njit(cache=True, fastmath=False)
def integrals(eps, alpha, lam, sigma, out):
    """The five film integrals of a sealed short film at (eps, alpha, lambda, sigma) into ``out`` (module
    docstring); returns (max, min) of the mid-plane suction g + q (the cavitation onset and minus the peak
    pressure factor, as :func:`frbfast.film.exact.integrals` returns them for open ends)."""
    pts = np.empty(N_SAMPLES + 2 * MAX_EXTREMA)
    vals = np.empty(N_SAMPLES + 2 * MAX_EXTREMA)
    n, gmax, gmin = _samples(eps, alpha, sigma, pts, vals)
    ca, sa = math.cos(alpha), math.sin(alpha)
    if lam <= 0.0:
        exact.half_film(eps, alpha, out)
        out[IDX_GN] -= 0.5 * math.pi * sigma * ca
        out[IDX_GT] -= 0.5 * math.pi * sigma * sa
        return gmax, gmin
    if lam >= gmax:
        exact.full_film(eps, alpha, out)
        out[IDX_GN] -= math.pi * sigma * ca
        out[IDX_GT] -= math.pi * sigma * sa
        return gmax, gmin
    pts = _breaks(eps, alpha, lam, sigma, pts, vals, n)
    acc = np.zeros(N_INTEGRALS)
    if pts.size == 0:
        _arc(0.0, TWO_PI, eps, alpha, lam, sigma, acc)
    else:
        for i in range(pts.size):
            b = pts[i + 1] if i + 1 < pts.size else pts[0] + TWO_PI
            if b > pts[i]:
                _arc(pts[i], b, eps, alpha, lam, sigma, acc)
    out[IDX_GN] = acc[0]
    out[IDX_GT] = acc[1]
    out[IDX_J] = acc[2]
    out[IDX_KN] = acc[3]
    out[IDX_KT] = acc[4]
    return gmax, gmin
