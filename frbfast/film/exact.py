"""Exact dimensionless short-bearing film integrals (docs/frb-model.md section 4).

The film shape function is

    g(psi) = cos(psi - alpha) / (1 + eps cos psi)^3,

and with ``lambda = dp_c / P0`` the film cavitates where ``g (1 - zeta^2) > lambda``
(``zeta = 2 z / L``). Everything here works in the Sommerfeld angle ``gamma``,

    1 + eps cos psi = s^2 / D,   D = 1 - eps cos gamma,   s = sqrt(1 - eps^2),
    cos psi = (cos gamma - eps) / D,   sin psi = s sin gamma / D,
    d psi = s d gamma / D,

in which ``g = H(gamma) / s^6`` with the trigonometric polynomial of degree 3

    H(gamma) = N(gamma) D(gamma)^2,   N = cos(alpha) (cos gamma - eps) + s sin(alpha) sin gamma.

In gamma every full-film integrand is a trigonometric polynomial (closed form over any arc),
and the cavitated-zone corrections are smooth apart from square-root edges at the break
points ``H = lambda s^6``. Width integrals are closed-form: where ``g > lambda`` the band
``|zeta| < zeta_c = sqrt(1 - lambda / g)`` is cavitated and

    integral over zeta of (p - p_a)/P0 = -(4/3) g (1 - zeta_c^3),   full-film width fraction = 1 - zeta_c.

The five integrals (``G_n, G_t`` pressure force, ``J`` shear, ``K_n, K_t`` drag) are

    G_n = -int cos(psi) g (1 - c3) d psi,     G_t = -int sin(psi) g (1 - c3) d psi,
    J   =  int (1 - c1) / (1 + eps cos psi) d psi,
    K_n =  int (1 - c1) sin(psi) / (1 + eps cos psi) d psi,
    K_t = -int (1 - c1) cos(psi) / (1 + eps cos psi) d psi,

with ``c1 = zeta_c`` and ``c3 = zeta_c^3`` where ``g > lambda`` (else 0). ``lambda = 0`` is the
thesis's half-film rule (closed form); ``lambda >= max g`` is the uncavitated film (closed form). H, its
stationary points and the extremes of g are :mod:`frbfast.film.shape`'s.
"""

import math

import numpy as np
from numba import njit

from .shape import MAX_STATIONARY, TWO_PI, H, coeffs, extremes, stationary_points

QUAD_TOL = 1e-13  # relative tolerance of the adaptive quadrature (cavitated arcs)
N_INTEGRALS = 5
IDX_GN, IDX_GT, IDX_J, IDX_KN, IDX_KT = 0, 1, 2, 3, 4

_GL_X, _GL_W = np.polynomial.legendre.leggauss(10)


# ---------------------------------------------------------------- closed forms over arcs


@njit(cache=True, fastmath=False)
def _psi_minus_gamma_over_eps(gam, eps, s):
    """(psi(gamma) - gamma) / eps, accurate for small eps."""
    c = math.cos(gam)
    sn = math.sin(gam)
    num = sn * (1.0 - eps * c / (1.0 + s))
    den = c * c - eps * c + s * sn * sn
    if eps == 0.0:
        return num / den
    return math.atan2(eps * num, den) / eps


@njit(cache=True, fastmath=False)
def _arc_integrals(a, b, eps, s, A, B, out):
    """Add the full-film integrals over the gamma arc [a, b] to ``out`` (raw, unscaled).

    out[0] += int N (cos g - eps),  out[1] += int N sin g,  out[2] += int 1,
    out[3] += int sin g / D,        out[4] += int (cos g - eps) / D.
    """
    ca, sa = math.cos(a), math.sin(a)
    cb, sb = math.cos(b), math.sin(b)
    dg = b - a
    # int N (cos - eps) = A(g/2 + sin2g/4) + B sin^2/2 - 2 eps A sin + eps B cos + eps^2 A g
    F1 = (
        A * (0.5 * dg + 0.5 * (sb * cb - sa * ca))
        + 0.5 * B * (sb * sb - sa * sa)
        - 2.0 * eps * A * (sb - sa)
        + eps * B * (cb - ca)
        + eps * eps * A * dg
    )
    # int N sin = A sin^2/2 + B(g/2 - sin2g/4) + eps A cos
    F2 = 0.5 * A * (sb * sb - sa * sa) + B * (0.5 * dg - 0.5 * (sb * cb - sa * ca)) + eps * A * (cb - ca)
    # int sin/D = ln(D(b)/D(a)) / eps
    x = (ca - cb) / (1.0 - eps * ca)
    if abs(eps * x) < 1e-10:
        F4 = x * (1.0 - 0.5 * eps * x)
    else:
        F4 = math.log1p(eps * x) / eps
    # int (cos - eps)/D = s * [ (psi - gamma) / eps ]_a^b - eps dg / (1 + s)
    F5 = s * (_psi_minus_gamma_over_eps(b, eps, s) - _psi_minus_gamma_over_eps(a, eps, s)) - eps * dg / (1.0 + s)
    out[0] += F1
    out[1] += F2
    out[2] += dg
    out[3] += F4
    out[4] += F5


@njit(cache=True, fastmath=False)
def _scale(raw, eps, s, out):
    """Film-region raw integrals -> (G_n, G_t, J, K_n, K_t)."""
    out[IDX_GN] = -raw[0] / s**5
    out[IDX_GT] = -raw[1] / s**4
    out[IDX_J] = raw[2] / s
    out[IDX_KN] = raw[3]
    out[IDX_KT] = -raw[4] / s


@njit(cache=True, fastmath=False)
def full_film(eps, alpha, out):
    """Uncavitated film (lambda >= max g), closed form.

    G_n = -pi cos(alpha) (1 + 2 eps^2) / s^5,  G_t = -pi sin(alpha) / s^3,
    J = 2 pi / s,  K_n = 0,  K_t = 2 pi eps / (s (1 + s)).
    """
    full_film_cs(eps, math.cos(alpha), math.sin(alpha), out)


@njit(cache=True, fastmath=False, inline="always")
def full_film_cs(eps, cos_alpha, sin_alpha, out):
    """:func:`full_film` with cos(alpha), sin(alpha) given."""
    s = math.sqrt((1.0 - eps) * (1.0 + eps))
    out[IDX_GN] = -math.pi * cos_alpha * (1.0 + 2.0 * eps * eps) / s**5
    out[IDX_GT] = -math.pi * sin_alpha / s**3
    out[IDX_J], out[IDX_KT] = full_film_shear(eps, s)
    out[IDX_KN] = 0.0


@njit(cache=True, fastmath=False, inline="always")
def full_film_shear(eps, s):
    """(J, K_t) of the uncavitated film, s = sqrt(1 - eps^2): J = 2 pi / s,
    K_t = 2 pi eps / (s (1 + s)) (K_n = 0)."""
    return TWO_PI / s, TWO_PI * eps / (s * (1.0 + s))


@njit(cache=True, fastmath=False, inline="always")
def full_film_shear_grad(eps, s):
    """(dJ/d eps, dK_t/d eps) of :func:`full_film_shear` (the other partials are 0)."""
    den = s + s * s
    return TWO_PI * eps / (s * s * s), TWO_PI * (den + eps * eps * (1.0 + 2.0 * s) / s) / (den * den)


@njit(cache=True, fastmath=False)
def half_film(eps, alpha, out):
    """Thesis cavitation rule (lambda = 0): film only where g <= 0, closed form.

    N <= 0 on the gamma arc [gamma0 + delta, gamma0 - delta + 2 pi] with
    gamma0 = atan2(s sin alpha, cos alpha), cos delta = eps cos(alpha) / sqrt(1 - eps^2 sin^2 alpha).
    """
    s, A, B = coeffs(eps, alpha)
    R = math.sqrt(A * A + B * B)
    g0 = math.atan2(B, A)
    c = eps * A / R
    c = min(1.0, max(-1.0, c))
    delta = math.acos(c)
    raw = np.zeros(N_INTEGRALS)
    _arc_integrals(g0 + delta, g0 - delta + TWO_PI, eps, s, A, B, raw)
    _scale(raw, eps, s, out)


# ---------------------------------------------------------------- cavitated arcs (lambda > 0)


@njit(cache=True, fastmath=False)
def _cav_integrand(gam, eps, A, B, lam_s6, f):
    """Raw cavitated-zone correction integrands at gamma (into f[0:5])."""
    c = math.cos(gam)
    sn = math.sin(gam)
    N = A * c + B * sn - eps * A
    D = 1.0 - eps * c
    H = N * D * D
    if H <= lam_s6:
        for k in range(N_INTEGRALS):
            f[k] = 0.0
        return
    zc = math.sqrt(1.0 - lam_s6 / H)
    z3 = zc * zc * zc
    f[0] = N * (c - eps) * z3
    f[1] = N * sn * z3
    f[2] = zc
    f[3] = zc * sn / D
    f[4] = zc * (c - eps) / D


@njit(cache=True, fastmath=False)
def _gl_panel(t0, t1, a, b, eps, A, B, lam_s6, res, ares):
    """Gauss-Legendre on the t-panel [t0, t1] of gamma = m - h cos(pi t)."""
    f = np.empty(N_INTEGRALS)
    for k in range(N_INTEGRALS):
        res[k] = 0.0
        ares[k] = 0.0
    hm = 0.5 * (b - a)
    mid = 0.5 * (a + b)
    ht = 0.5 * (t1 - t0)
    mt = 0.5 * (t1 + t0)
    for i in range(_GL_X.size):
        t = mt + ht * _GL_X[i]
        gam = mid - hm * math.cos(math.pi * t)
        jac = hm * math.pi * math.sin(math.pi * t) * ht * _GL_W[i]
        _cav_integrand(gam, eps, A, B, lam_s6, f)
        for k in range(N_INTEGRALS):
            res[k] += jac * f[k]
            ares[k] += abs(jac * f[k])


@njit(cache=True, fastmath=False)
def _cavitated_arc(a, b, eps, A, B, lam_s6, out):
    """Adaptive quadrature of the correction integrands over the cavitated gamma arc [a, b].

    gamma = (a+b)/2 - (b-a)/2 cos(pi t) removes the square-root edges at the break points;
    panels are halved until the two halves agree with the whole panel. A panel's halves become
    its children's wholes (kept on the stack, not recomputed: the same sums, a third fewer
    integrand evaluations).
    """
    stack0 = np.empty(200)
    stack1 = np.empty(200)
    stackw = np.empty((200, N_INTEGRALS))  # each pending panel's whole-panel sum
    whole = np.empty(N_INTEGRALS)
    aw = np.empty(N_INTEGRALS)
    left = np.empty(N_INTEGRALS)
    al = np.empty(N_INTEGRALS)
    right = np.empty(N_INTEGRALS)
    ar = np.empty(N_INTEGRALS)
    scale = np.empty(N_INTEGRALS)
    _gl_panel(0.0, 1.0, a, b, eps, A, B, lam_s6, whole, aw)
    for k in range(N_INTEGRALS):
        scale[k] = aw[k] + 1e-300
        stackw[0, k] = whole[k]
    n = 1
    stack0[0] = 0.0
    stack1[0] = 1.0
    while n > 0:
        n -= 1
        t0 = stack0[n]
        t1 = stack1[n]
        tm = 0.5 * (t0 + t1)
        for k in range(N_INTEGRALS):
            whole[k] = stackw[n, k]
        _gl_panel(t0, tm, a, b, eps, A, B, lam_s6, left, al)
        _gl_panel(tm, t1, a, b, eps, A, B, lam_s6, right, ar)
        ok = True
        for k in range(N_INTEGRALS):
            if abs(left[k] + right[k] - whole[k]) > QUAD_TOL * scale[k] * max(t1 - t0, 1e-3):
                ok = False
                break
        if ok or n >= 196 or (t1 - t0) < 1e-12:
            for k in range(N_INTEGRALS):
                out[k] += left[k] + right[k]
        else:
            stack0[n] = tm
            stack1[n] = t1
            stack0[n + 1] = t0
            stack1[n + 1] = tm
            for k in range(N_INTEGRALS):
                stackw[n, k] = right[k]
                stackw[n + 1, k] = left[k]
            n += 2


@njit(cache=True, fastmath=False)
def _bisect_H(lo, hi, eps, A, B, lam_s6):
    """Root of H - lam_s6 on a monotone bracket [lo, hi]."""
    flo = H(lo, eps, A, B)[0] - lam_s6
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        fm, dm = H(mid, eps, A, B)
        fm -= lam_s6
        if fm == 0.0:
            return mid
        if (fm > 0.0) == (flo > 0.0):
            lo, flo = mid, fm
        else:
            hi = mid
    return 0.5 * (lo + hi)


@njit(cache=True, fastmath=False)
def cavitated_arcs(eps, alpha, lam):
    """Break points of the cavitated zone: arcs in gamma where H > lambda s^6.

    Returns an (n, 2) array of [start, end] angles (gamma).
    """
    gam, hval, gs = stationary_points(eps, alpha)
    return _arcs(eps, alpha, lam, gam, gs)


@njit(cache=True, fastmath=False)
def _arcs(eps, alpha, lam, gam, gs):
    """:func:`cavitated_arcs` from the stationary points gam and the turn's start gs
    (:func:`stationary_points`)."""
    s, A, B = coeffs(eps, alpha)
    lam_s6 = lam * s**6
    m = gam.size
    # monotone pieces between consecutive stationary points, over the turn [gs, gs + 2 pi]
    knots = np.empty(m + 2)
    knots[0] = gs
    for i in range(m):  # a loop, not a slice assignment: would compile numba's shape-mismatch message
        knots[1 + i] = gam[i]
    knots[m + 1] = gs + TWO_PI
    arcs = np.empty((MAX_STATIONARY, 2))
    na = 0
    inside = False
    start = 0.0
    for i in range(m + 1):
        lo = knots[i]
        hi = knots[i + 1]
        flo = H(lo, eps, A, B)[0] - lam_s6
        fhi = H(hi, eps, A, B)[0] - lam_s6
        if (flo > 0.0) != (fhi > 0.0):
            r = _bisect_H(lo, hi, eps, A, B, lam_s6)
            if fhi > 0.0:
                inside = True
                start = r
            elif inside and na < MAX_STATIONARY:
                arcs[na, 0] = start
                arcs[na, 1] = r
                na += 1
                inside = False
    return arcs[:na]


@njit(cache=True, fastmath=False)
def integrals(eps, alpha, lam, out):
    """The five film integrals at (eps, alpha, lambda) into ``out`` (see module docstring).

    lambda = 0: closed form (half film). lambda >= max g: closed form (full film).
    Otherwise: full-film closed form plus adaptive quadrature of the cavitated arcs.
    Returns (max g, min g): the cavitation onset lambda* and minus the peak-pressure factor Pi.
    """
    gam, hval, gs = stationary_points(eps, alpha)  # once, for the onset and the arcs
    gmax, gmin = extremes(eps, alpha, hval, gs)
    if lam <= 0.0:
        half_film(eps, alpha, out)
        return gmax, gmin
    if lam >= gmax:
        full_film(eps, alpha, out)
        return gmax, gmin
    s, A, B = coeffs(eps, alpha)
    lam_s6 = lam * s**6
    arcs = _arcs(eps, alpha, lam, gam, gs)
    corr = np.zeros(N_INTEGRALS)
    for i in range(arcs.shape[0]):
        _cavitated_arc(arcs[i, 0], arcs[i, 1], eps, A, B, lam_s6, corr)
    full_film(eps, alpha, out)
    out[IDX_GN] += corr[0] / s**5
    out[IDX_GT] += corr[1] / s**4
    out[IDX_J] -= corr[2] / s
    out[IDX_KN] -= corr[3]
    out[IDX_KT] += corr[4] / s
    return gmax, gmin


@njit(cache=True, fastmath=False)
def integrals_batch(eps, alpha, lam):
    """Vectorised :func:`integrals`: returns (n, 5) integrals, (n,) max g and (n,) min g."""
    n = eps.size
    res = np.empty((n, N_INTEGRALS))
    gmax = np.empty(n)
    gmin = np.empty(n)
    for i in range(n):
        gmax[i], gmin[i] = integrals(eps[i], alpha[i], lam[i], res[i])
    return res, gmax, gmin


# ---------------------------------------------------------------- derivatives


@njit(cache=True, fastmath=False, inline="always")
def full_film_grad_cs(eps, ca, sa, s, dout):
    """d/d(eps, alpha) of the full-film closed forms (d/d lambda = 0); ca, sa = cos(alpha),
    sin(alpha)."""
    f = 1.0 + 2.0 * eps * eps
    dout[IDX_GN, 0] = -math.pi * ca * (4.0 * eps / s**5 + 5.0 * eps * f / s**7)
    dout[IDX_GN, 1] = math.pi * sa * f / s**5
    dout[IDX_GT, 0] = -3.0 * math.pi * sa * eps / s**5
    dout[IDX_GT, 1] = -math.pi * ca / s**3
    dout[IDX_J, 0], dout[IDX_KT, 0] = full_film_shear_grad(eps, s)
    dout[IDX_J, 1] = 0.0
    dout[IDX_KN, 0] = 0.0
    dout[IDX_KN, 1] = 0.0
    dout[IDX_KT, 1] = 0.0
    for q in range(N_INTEGRALS):
        dout[q, 2] = 0.0


@njit(cache=True, fastmath=False)
def integrals_grad_fd(eps, alpha, lam, dout):
    """d/d(eps, alpha, lambda) of :func:`integrals` into dout (5, 3) by central differences (steps 1e-6
    min(1, 1 - eps), 1e-6 and 1e-6 lambda): the derivatives where a table falls back to this solver."""
    hp = np.empty(N_INTEGRALS)
    hm = np.empty(N_INTEGRALS)
    he = 1e-6 * min(1.0, 1.0 - eps)
    steps = (he, 1e-6, 1e-6 * lam)
    for d in range(3):
        h = steps[d]
        if h == 0.0:
            for q in range(N_INTEGRALS):
                dout[q, d] = 0.0
            continue
        e1, a1, l1 = eps, alpha, lam
        e2, a2, l2 = eps, alpha, lam
        if d == 0:
            e1 += h
            e2 -= h
        elif d == 1:
            a1 += h
            a2 -= h
        else:
            l1 += h
            l2 -= h
        integrals(e1, a1, l1, hp)
        integrals(e2, a2, l2, hm)
        for q in range(N_INTEGRALS):
            dout[q, d] = (hp[q] - hm[q]) / (2.0 * h)
