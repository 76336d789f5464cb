"""One short-bearing film: physical state -> forces, torques, drag and pressures (compiled).

Conventions (spec sections 1-4). The film lies between an inner body and an outer body; the
inner body's centre sits at (dx, dy) relative to the outer body's and moves at (vx, vy)
relative to it; the surfaces turn at w_inner and w_outer (rad/s, +z). The film thickness is
``h = C + dx cos(theta) + dy sin(theta)``, so a body displaced to +x has its smallest gap at
theta = pi, and the surfaces move towards increasing theta when w > 0.

With (dx, dy) = e (cos phi, sin phi), eps = e / C and the wedge speed wbar,

    u = ((vx + dy wbar) / C, (vy - dx wbar) / C) = V (cos(phi + alpha), sin(phi + alpha)),
    P0 = 3 mu L^2 V / (2 C^2),    lambda = dp_c / P0,

so V and alpha are defined without dividing by e (the centred film is regular). Outputs:

    pressure force on the inner body      F_r, F_t = mu R L^3 V / C^2 * (G_n, G_t)     [B.19-B.20]
    shear torque on the inner body        T_in  = -mu du R_in^2  L J / C               [2.13-2.14]
    shear torque on the outer body        T_out = +mu du R_out^2 L J / C
    drag (traction) force on inner body   D_r, D_t = -mu du R L / C * (K_n, K_t)
    peak pressure                          p_a + P0 max(-g);  lowest  p_a + max(-P0 max g, -dp_c)

with du = w_in R_in - w_out R_out, R the mean radius, R_in = R - C/2, R_out = R + C/2; (r, t)
the radial and tangential unit vectors of phi. The drag is the traction integral
``int tau (sin theta, -cos theta) R dz dtheta`` (the thesis's [B.31-B.32] omit the area R L).
The outer body gets minus the inner body's pressure and drag forces.
"""

import math

import numpy as np
from numba import njit

from . import exact, rectangle, table_kernel
from .exact import IDX_GN, IDX_GT, IDX_J, IDX_KN, IDX_KT, N_INTEGRALS, TWO_PI

# packed film parameters
P_C, P_L, P_R, P_MU, P_PA, P_PCAV, P_WEDGE, P_SHEAR, P_METHOD, P_NRECT = range(10)
N_FILM_PARAMS = 10
WEDGE_MEAN, WEDGE_THESIS = 0, 1
SHEAR_CAVITATED, SHEAR_FULL = 0, 1
METHOD_EXACT, METHOD_TABLE, METHOD_RECTANGLE = 0, 1, 2

# outputs
(O_FX, O_FY, O_DX, O_DY, O_TIN, O_TOUT, O_PMAX, O_PMIN, O_EPS, O_V, O_LAM, O_ALPHA) = range(12)
N_OUT = 12
NO_TABLE = np.zeros(1)      # tmeta / tdata placeholder for the exact and rectangle methods


@njit(cache=True)
def wedge_speed(w_inner, w_outer, mode):
    """Wedge speed wbar (rad/s): mean (w_I + w_O)/2, or the thesis's (w_I - w_O)/2 [2.3]."""
    if mode == WEDGE_THESIS:
        return 0.5 * (w_inner - w_outer)
    return 0.5 * (w_inner + w_outer)


@njit(cache=True)
def film_state(C, dx, dy, vx, vy, wbar):
    """(eps, phi, V, alpha) of a film: eccentricity ratio, attitude (rad), squeeze-wedge speed
    V (1/s) and its angle alpha (rad) relative to the displacement."""
    eps = math.hypot(dx, dy) / C
    phi = math.atan2(dy, dx)
    ux = (vx + dy * wbar) / C
    uy = (vy - dx * wbar) / C
    V = math.hypot(ux, uy)
    alpha = exact._wrap(math.atan2(uy, ux) - phi)
    return eps, phi, V, alpha


@njit(cache=True)
def film_lambda(fp, V):
    """lambda = dp_c / P0 with P0 = 3 mu L^2 V / (2 C^2); 0 in the literal-thesis mode."""
    dpc = fp[P_PA] - fp[P_PCAV]
    if dpc <= 0.0:
        return 0.0
    P0 = 1.5 * fp[P_MU] * fp[P_L] ** 2 * V / fp[P_C] ** 2
    if P0 <= 0.0:
        return np.inf
    return dpc / P0


@njit(cache=True)
def dimensionless(fp, tmeta, tdata, eps, alpha, lam, phi, out):
    """The five integrals by the method in fp; returns (max g, min g).

    tmeta, tdata are the packed look-up table (:mod:`frbfast.film.tables`); empty arrays when
    the method is not "table".
    """
    method = int(fp[P_METHOD])
    if method == METHOD_RECTANGLE:
        return rectangle.integrals(eps, alpha, lam, phi, int(fp[P_NRECT]), out)
    if method == METHOD_TABLE:
        return table_kernel.integrals(tmeta, tdata, eps, alpha, lam, out)
    return exact.integrals(eps, alpha, lam, out)


@njit(cache=True)
def assemble(fp, eps, phi, V, alpha, lam, I, gmax, gmin, w_inner, w_outer, out):
    """Physical outputs from the dimensionless integrals I (see module docstring)."""
    C = fp[P_C]
    L = fp[P_L]
    R = fp[P_R]
    mu = fp[P_MU]
    dpc = fp[P_PA] - fp[P_PCAV]
    cph = math.cos(phi)
    sph = math.sin(phi)
    kp = mu * R * L ** 3 * V / C ** 2
    fr = kp * I[IDX_GN]
    ft = kp * I[IDX_GT]
    out[O_FX] = fr * cph - ft * sph
    out[O_FY] = fr * sph + ft * cph
    J = I[IDX_J]
    Kn = I[IDX_KN]
    Kt = I[IDX_KT]
    if int(fp[P_SHEAR]) == SHEAR_FULL:
        s = math.sqrt((1.0 - eps) * (1.0 + eps))
        J = TWO_PI / s
        Kn = 0.0
        Kt = TWO_PI * eps / (s * (1.0 + s))
    r_in = R - 0.5 * C
    r_out = R + 0.5 * C
    du = w_inner * r_in - w_outer * r_out
    out[O_TIN] = -mu * du * r_in * r_in * L * J / C
    out[O_TOUT] = mu * du * r_out * r_out * L * J / C
    kd = -mu * du * R * L / C
    dr = kd * Kn
    dt = kd * Kt
    out[O_DX] = dr * cph - dt * sph
    out[O_DY] = dr * sph + dt * cph
    P0 = 1.5 * mu * L * L * V / (C * C)
    out[O_PMAX] = fp[P_PA] + P0 * max(-gmin, 0.0)
    out[O_PMIN] = fp[P_PA] - min(P0 * max(gmax, 0.0), max(dpc, 0.0))
    out[O_EPS] = eps
    out[O_V] = V
    out[O_LAM] = lam
    out[O_ALPHA] = alpha


@njit(cache=True)
def film_outputs(fp, tmeta, tdata, dx, dy, vx, vy, w_inner, w_outer, out):
    """All outputs of one film into ``out`` (length N_OUT).

    An eccentricity ratio >= 1 (contact) gives NaN outputs; callers check eps first.
    """
    wbar = wedge_speed(w_inner, w_outer, int(fp[P_WEDGE]))
    eps, phi, V, alpha = film_state(fp[P_C], dx, dy, vx, vy, wbar)
    if not eps < 1.0:
        for k in range(N_OUT):
            out[k] = np.nan
        out[O_EPS] = eps
        return
    lam = film_lambda(fp, V)
    I = np.empty(N_INTEGRALS)
    gmax, gmin = dimensionless(fp, tmeta, tdata, eps, alpha, lam, phi, I)
    assemble(fp, eps, phi, V, alpha, lam, I, gmax, gmin, w_inner, w_outer, out)


@njit(cache=True)
def film_outputs_batch(fp, tmeta, tdata, dx, dy, vx, vy, w_inner, w_outer):
    """Vectorised :func:`film_outputs` over equal-length 1-D state arrays."""
    n = dx.size
    res = np.empty((n, N_OUT))
    for i in range(n):
        film_outputs(fp, tmeta, tdata, dx[i], dy[i], vx[i], vy[i], w_inner[i], w_outer[i], res[i])
    return res
