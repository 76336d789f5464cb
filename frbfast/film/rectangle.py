"""The thesis's n-point rectangle rule around the circumference [B.11].

The circumference is sampled at the housing-fixed angles ``theta_k = 2 pi k / n``; the width
integral at each sample is the closed form of :mod:`frbfast.film.exact` (so the only
approximation is the rule in theta, as in the thesis), or that of the flux-continuous profile
(film_model "short_flux_continuous": the one run-time form of that film, for measuring what the
profile changes; :func:`frbfast.builders.reynolds.short_flux_continuous` is its adaptive reference). This is kept to reproduce and
benchmark the thesis method: its kinks (the cavitation boundary falls between samples) make
the right-hand side of the equations of motion rough, so never feed it to a high-order
integrator for production runs.
"""

import math

from numba import njit

from . import sealed
from .exact import IDX_GN, IDX_GT, IDX_J, IDX_KN, IDX_KT, N_INTEGRALS
from .shape import TWO_PI


@njit(cache=True, fastmath=False)
def integrals(eps, alpha, lam, phi, n, out, flux_continuous=False, sigma=0.0):
    """Rectangle-rule film integrals with n samples at theta_k = 2 pi k / n.

    Where g = cos(psi - alpha) / H^3 > lambda the width profile is the parabola -g (1 - zeta^2) clipped
    at -lambda (the short film of docs/frb-model.md section 2, zeta_c = sqrt(1 - lambda / g) the clip),
    or with ``flux_continuous`` the profile that meets -lambda with zero slope, the short limit of
    the Swift-Stieber film (section 8):

        pi = -lambda + g (|zeta| - zeta_c)^2 outside |zeta| < zeta_c = 1 - sqrt(lambda / g),
        (3/4) int pi dzeta = -(3/2) lambda + (1/2) lambda^(3/2) g^(-1/2),  full-film fraction sqrt(lambda / g).

    Parameters
    ----------
    eps, alpha, lam : float   eccentricity ratio, squeeze-wedge angle (rad), lambda = dp_c / P0
    phi : float               attitude of the displacement (rad); psi_k = theta_k - phi
    n : int                   number of samples
    out : ndarray (5,)        G_n, G_t, J, K_n, K_t
    flux_continuous : bool    the flux-continuous profile instead of the clipped parabola
    sigma : float             sealed ends (sigma = C^3 / (2 mu L c_s) > 0): the clipped profile of
                              :mod:`frbfast.film.sealed` (its weights), so that the rule converges to that
                              module's integrals as n grows; g is then the mid-plane suction g + q

    Returns (max g, min g) over the samples.
    """
    for k in range(N_INTEGRALS):
        out[k] = 0.0
    dth = TWO_PI / n
    gmax = -1e300
    gmin = 1e300
    for k in range(n):
        psi = k * dth - phi
        cp = math.cos(psi)
        sp = math.sin(psi)
        one = 1.0 + eps * cp
        if sigma > 0.0:
            w, f, g = sealed.weights(psi, eps, alpha, lam, sigma)
        else:
            g = math.cos(psi - alpha) / one**3
            if g > lam and flux_continuous:
                r = math.sqrt(lam / g)
                w = -1.5 * lam + 0.5 * lam * r  # (3/4) of the width integral
                f = r
            elif g > lam:
                zc = math.sqrt(1.0 - lam / g) if lam > 0.0 else 1.0
                w = -g * (1.0 - zc * zc * zc)  # (3/4) of the width integral
                f = 1.0 - zc
            else:
                w = -g
                f = 1.0
        gmax = max(gmax, g)
        gmin = min(gmin, g)
        out[IDX_GN] += cp * w * dth
        out[IDX_GT] += sp * w * dth
        out[IDX_J] += f / one * dth
        out[IDX_KN] += f * sp / one * dth
        out[IDX_KT] -= f * cp / one * dth
    return gmax, gmin
