"""Independent truth: adaptive quadrature straight from the pressure field p(theta, z) (scipy).

Nothing here uses the Sommerfeld substitution or the closed forms of :mod:`.exact`: the
pressure is the short-bearing solution [B.8] clipped at the cavitation pressure, integrated
in the housing angle theta and the axial coordinate z with scipy's adaptive rules; the
pressure-gradient torque integrates h dp/dtheta from the field's own derivative. It is slow
(about a second per state) and exists for the tests and the benchmarks.
"""

import math

import numpy as np
from scipy import integrate, optimize

from . import dispatch


def _film(fp, dx, dy, vx, vy, w_inner, w_outer):
    C, L, R, mu = fp[dispatch.P_C], fp[dispatch.P_L], fp[dispatch.P_R], fp[dispatch.P_MU]
    pa = fp[dispatch.P_PA]
    pcav = pa - fp[dispatch.P_DPC]  # the cavitation pressure this truth clips at
    wbar = 0.5 * (w_inner - w_outer) if int(fp[dispatch.P_WEDGE]) == dispatch.WEDGE_THESIS else 0.5 * (w_inner + w_outer)

    def h(th):
        return C + dx * math.cos(th) + dy * math.sin(th)

    def numer(th):
        return (vx + dy * wbar) * math.cos(th) + (vy - dx * wbar) * math.sin(th)

    seal = 0.5 * L * fp[dispatch.P_SEAL]  # L / (2 c_s): the end seals' pressure per unit source (0: open)

    def p(th, z):
        """Absolute pressure [B.8] (with the end seals' uniform part, docs/frb-model.md section 12) clipped at
        the cavitation pressure."""
        q = 6.0 * mu * numer(th) / h(th) ** 3 * (z * z - 0.25 * L * L) - seal * numer(th)
        return max(pa + q, pcav)

    return C, L, R, mu, pa, pcav, wbar, h, numer, p, seal


def pressure_field(fp, dx, dy, vx, vy, w_inner, w_outer, theta, z):
    """Absolute pressure p(theta, z) (Pa) on a grid: theta (rad) and z (m) broadcast together."""
    p = _film(fp, dx, dy, vx, vy, w_inner, w_outer)[-2]
    th, zz = np.broadcast_arrays(np.asarray(theta, float), np.asarray(z, float))
    return np.vectorize(p)(th, zz)


def film_outputs(fp, dx, dy, vx, vy, w_inner, w_outer, epsrel=1e-12):
    """Same outputs as :func:`frbfast.film.dispatch.film_outputs`, by nested adaptive quadrature."""
    C, L, R, mu, pa, pcav, wbar, h, numer, p, seal = _film(fp, dx, dy, vx, vy, w_inner, w_outer)
    dpc = fp[dispatch.P_DPC]

    def z_cav(th, side=0.0):
        """Half-width of the cavitated band at theta (0 if none): where p(theta, z) = p_cav.

        With dp_c = 0 the band is the whole width wherever the film sucks (numer > 0) and jumps
        there; ``side`` (the sign of numer inside the current panel) keeps the panel's own branch
        at its ends so that the adaptive rule never meets the jump inside a panel.
        """
        nu = numer(th)
        if dpc <= 0.0:
            sucks = side > 0.0 if side != 0.0 else nu > 0.0
            return 0.5 * L if sucks else 0.0
        if nu <= 0.0:
            return 0.0
        zz = 0.25 * L * L - (dpc - seal * nu) * h(th) ** 3 / (6.0 * mu * nu)
        return min(math.sqrt(zz), 0.5 * L) if zz > 0.0 else 0.0

    def width_pressure(th, side):
        zc = z_cav(th, side)
        f = lambda z: p(th, z) - pa
        if zc <= 0.0:
            if dpc <= 0.0:  # the uncavitated branch of the panel: the parabola in z, unclipped
                return -6.0 * mu * numer(th) / h(th) ** 3 * L**3 / 6.0 - seal * numer(th) * L
            return integrate.quad(f, -0.5 * L, 0.5 * L, epsabs=0.0, epsrel=1e-13)[0]
        if zc >= 0.5 * L:
            return (pcav - pa) * L
        inner = integrate.quad(f, zc, 0.5 * L, epsabs=0.0, epsrel=1e-13)[0]
        return 2.0 * inner + 2.0 * zc * (pcav - pa)

    r_in = R - 0.5 * C
    r_out = R + 0.5 * C
    du = w_inner * r_in - w_outer * r_out
    full_shear = int(fp[dispatch.P_SHEAR]) == dispatch.SHEAR_FULL

    def dp_dtheta_width(th, side):
        """int dp/dtheta dz across the width, from the parabola's theta-derivative where the film is
        full (zero in the cavitated band): 6 mu (d/dtheta numer / h^3) int_{|z| > z_c} (z^2 - L^2/4) dz."""
        zc = min(z_cav(th, side), 0.5 * L)
        c, sn = math.cos(th), math.sin(th)
        hh = h(th)
        d_numer = -(vx + dy * wbar) * sn + (vy - dx * wbar) * c
        d_h = -dx * sn + dy * c
        d_ratio = d_numer / hh**3 - 3.0 * numer(th) * d_h / hh**4
        return 6.0 * mu * d_ratio * 2.0 * (-(L**3) / 12.0 - zc**3 / 3.0 + L * L * zc / 4.0) - seal * d_numer * (L - 2.0 * zc)

    def integrand(th, side):
        wp = width_pressure(th, side)
        film_width = L if full_shear else L - 2.0 * z_cav(th, side)
        tau = mu * du / h(th)  # shear stress on the outer surface, along +theta
        return np.array(
            [
                wp * R * math.cos(th),
                wp * R * math.sin(th),
                tau * film_width,
                -tau * film_width * R * math.sin(th),
                tau * film_width * R * math.cos(th),
                h(th) * dp_dtheta_width(th, side),
            ]
        )

    # break points: the cavitation boundary at z = 0 and the smallest gap
    grid = np.linspace(0.0, 2.0 * math.pi, 2049)
    pts = [math.atan2(-dy, -dx) % (2.0 * math.pi)]
    zc = np.array([z_cav(t) for t in grid])
    if dpc <= 0.0:
        zc = np.array([numer(t) for t in grid])
    cav = zc > 0.0
    for i in np.nonzero(cav[1:] != cav[:-1])[0]:
        a, b = grid[i], grid[i + 1]
        g = lambda t: (numer(t) * (6.0 * mu * 0.25 * L * L / h(t) ** 3 + seal)) - dpc
        if dpc <= 0.0:
            g = numer
        try:
            pts.append(optimize.brentq(g, a, b, xtol=1e-15))
        except ValueError:
            pts.append(0.5 * (a + b))
    if seal > 0.0 and dpc > 0.0:  # where the band reaches the seals (the whole width cavitated)
        across = np.array([seal * numer(t) - dpc for t in grid])
        for i in np.nonzero((across[1:] > 0) != (across[:-1] > 0))[0]:
            pts.append(optimize.brentq(lambda t: seal * numer(t) - dpc, grid[i], grid[i + 1], xtol=1e-15))
    pts = sorted(set(pts))
    edges = [0.0] + [t for t in pts if 0.0 < t < 2.0 * math.pi] + [2.0 * math.pi]
    total = np.zeros(6)
    for a, b in zip(edges[:-1], edges[1:]):
        side = math.copysign(1.0, numer(0.5 * (a + b)))
        total += integrate.quad_vec(lambda t: integrand(t, side), a, b, epsabs=0.0, epsrel=epsrel, limit=2000)[0]
    fx, fy, shear, dgx, dgy, h_dp = total
    out = np.full(dispatch.N_OUT, np.nan)
    out[dispatch.O_FX], out[dispatch.O_FY] = fx, fy
    out[dispatch.O_TOUT] = shear * r_out * r_out
    out[dispatch.O_TIN] = -shear * r_in * r_in
    if int(fp[dispatch.P_TORQUE]) == dispatch.TORQUE_FULL:
        # the pressure-gradient shear -(h/2) dp/dx drags both surfaces along the flow: torque
        # -(r^2 / 2R) int int h dp/dtheta dtheta dz on each (from the field, not from the force)
        out[dispatch.O_TIN] += -r_in * r_in / (2.0 * R) * h_dp
        out[dispatch.O_TOUT] += -r_out * r_out / (2.0 * R) * h_dp
    out[dispatch.O_DX], out[dispatch.O_DY] = dgx, dgy
    # peak and lowest pressure on the mid-plane z = 0
    pmid = np.array([p(t, 0.0) for t in grid])
    k_hi, k_lo = int(np.argmax(pmid)), int(np.argmin(pmid))
    hi = (grid[max(k_hi - 1, 0)], grid[min(k_hi + 1, 2048)])
    lo = (grid[max(k_lo - 1, 0)], grid[min(k_lo + 1, 2048)])
    out[dispatch.O_PMAX] = -optimize.minimize_scalar(
        lambda t: -p(t, 0.0), bounds=hi, method="bounded", options={"xatol": 1e-13}
    ).fun
    out[dispatch.O_PMIN] = optimize.minimize_scalar(
        lambda t: p(t, 0.0), bounds=lo, method="bounded", options={"xatol": 1e-13}
    ).fun
    out[dispatch.O_PMAX] = max(out[dispatch.O_PMAX], pmid.max())
    out[dispatch.O_PMIN] = min(out[dispatch.O_PMIN], pmid.min())
    out[dispatch.O_EPS] = math.hypot(dx, dy) / C
    return out
