"""The film shape of the short-bearing film (docs/frb-model.md section 4) in the Sommerfeld angle gamma:

    g(psi) = cos(psi - alpha) / (1 + eps cos psi)^3 = H(gamma) / s^6,   s = sqrt(1 - eps^2),
    H(gamma) = N(gamma) D(gamma)^2,   N = A cos gamma + B sin gamma - eps A,   D = 1 - eps cos gamma,

with A = cos(alpha), B = s sin(alpha): H, its derivatives, its stationary points over one turn (H' is a
trigonometric polynomial of degree 3: at most six roots) and the extremes of g, whose maximum is the
cavitation onset lambda* and whose minimum is minus the dimensionless peak pressure. The exact integrals
(:mod:`frbfast.film.exact`) and the sealed ends (:mod:`frbfast.film.sealed`) integrate between these points.
"""

import math

import numpy as np
from numba import njit

TWO_PI = 2.0 * math.pi
N_SAMPLES = 96  # samples of H' around the circle when bracketing its roots
MAX_STATIONARY = 8  # H' is a degree-3 trigonometric polynomial: at most 6 roots


@njit(cache=True, fastmath=False)
def wrap_angle(angle):
    """Wrap an angle (rad) to (-pi, pi]."""
    a = angle - TWO_PI * math.floor((angle + math.pi) / TWO_PI)
    if a <= -math.pi:
        a += TWO_PI
    return a


@njit(cache=True, fastmath=False)
def coeffs(eps, alpha):
    """s = sqrt(1 - eps^2) and the coefficients of N = A cos g + B sin g - eps A."""
    s = math.sqrt((1.0 - eps) * (1.0 + eps))
    return s, math.cos(alpha), s * math.sin(alpha)


@njit(cache=True, fastmath=False)
def H(gam, eps, A, B):
    """H(gamma) = N D^2 and its first derivative."""
    c = math.cos(gam)
    sn = math.sin(gam)
    N = A * c + B * sn - eps * A
    Np = -A * sn + B * c
    D = 1.0 - eps * c
    Dp = eps * sn
    return N * D * D, Np * D * D + 2.0 * N * D * Dp


@njit(cache=True, fastmath=False)
def _dH2(gam, eps, A, B):
    """H'(gamma) and H''(gamma)."""
    c = math.cos(gam)
    sn = math.sin(gam)
    N = A * c + B * sn - eps * A
    Np = -A * sn + B * c
    Npp = -A * c - B * sn
    D = 1.0 - eps * c
    Dp = eps * sn
    Dpp = eps * c
    d1 = Np * D * D + 2.0 * N * D * Dp
    d2 = Npp * D * D + 4.0 * Np * D * Dp + 2.0 * N * (Dp * Dp + D * Dpp)
    return d1, d2


@njit(cache=True, fastmath=False)
def _refine_root_dH(a, b, fa, eps, A, B):
    """Root of H' in [a, b] (sign change given) by safeguarded Newton."""
    lo, hi, flo = a, b, fa
    x = 0.5 * (lo + hi)
    for _ in range(100):
        d1, d2 = _dH2(x, eps, A, B)
        if d1 == 0.0:
            return x
        if (d1 > 0.0) == (flo > 0.0):
            lo, flo = x, d1
        else:
            hi = x
        xn = x - d1 / d2 if d2 != 0.0 else 0.5 * (lo + hi)
        if not (lo < xn < hi):
            xn = 0.5 * (lo + hi)
        if abs(xn - x) <= 1e-15 * (1.0 + abs(x)):
            return xn
        x = xn
        if hi - lo < 1e-15 * (1.0 + abs(x)):
            break
    return x


@njit(cache=True, fastmath=False)
def stationary_points(eps, alpha):
    """Stationary points of H over one turn, starting at the minimum of N.

    Returns
    -------
    gam : ndarray (n,)   angles gamma in [gs, gs + 2 pi), increasing
    hval : ndarray (n,)  H at those angles
    gs : float           start of the turn (centre of the N < 0 arc)
    """
    s, A, B = coeffs(eps, alpha)
    gs = math.atan2(B, A) + math.pi
    gam = np.empty(MAX_STATIONARY)
    hval = np.empty(MAX_STATIONARY)
    n = 0
    step = TWO_PI / N_SAMPLES
    xa = gs
    fa = H(xa, eps, A, B)[1]
    for k in range(1, N_SAMPLES + 1):
        xb = gs + k * step
        fb = H(xb, eps, A, B)[1]
        r = 0.0
        found = False
        if fb == 0.0:
            r = xb
            found = True
        elif (fa > 0.0 and fb < 0.0) or (fa < 0.0 and fb > 0.0):
            r = _refine_root_dH(xa, xb, fa, eps, A, B)
            found = True
        if found and n < MAX_STATIONARY and (n == 0 or r > gam[n - 1] + 1e-13):
            gam[n] = r
            hval[n] = H(r, eps, A, B)[0]
            n += 1
        xa, fa = xb, fb
    return gam[:n], hval[:n], gs


@njit(cache=True, fastmath=False)
def g_extremes(eps, alpha):
    """(max g, min g) over the circumference; the cavitation onset is lambda* = max g.

    The dimensionless peak pressure is ``Pi = -min g``.
    """
    gam, hval, gs = stationary_points(eps, alpha)
    return extremes(eps, alpha, hval, gs)


@njit(cache=True, fastmath=False)
def extremes(eps, alpha, hval, gs):
    """:func:`g_extremes` from the stationary values hval of H and the turn's start gs
    (:func:`stationary_points`)."""
    s, A, B = coeffs(eps, alpha)
    hmax = -1e300
    hmin = 1e300
    for i in range(hval.size):
        if hval[i] > hmax:
            hmax = hval[i]
        if hval[i] < hmin:
            hmin = hval[i]
    # the start point is the centre of the N < 0 arc; include it for safety
    h0 = H(gs, eps, A, B)[0]
    hmin = min(hmin, h0)
    s6 = s**6
    return hmax / s6, hmin / s6
