"""One FRB's thermal films (docs/frb-model.md section 11), for any model that carries their temperatures as
states: the films' packed parameters at the current temperatures (viscosity and, with thermal growth,
clearance), their flows and speeds, the heat balances of the two films and the ring, those balances' own
Jacobian rows, and the row of thermal outputs along a run. The point mass's model
(:mod:`frbfast.models.point_mass_thermal`) and the rotor's (:mod:`frbfast.models.rotor_frb_thermal`) call
them with their own states and their thermal block's place in the packed parameters."""

import math

from numba import njit

from ..film import dispatch
from . import thermal_block
from .thermal_block import (
    TH_BETA,
    TH_CI_OFF,
    TH_CI_SLOPE,
    TH_CO_OFF,
    TH_CO_SLOPE,
    TH_CP,
    TH_CRING,
    TH_DPS,
    TH_GROWTH,
    TH_HAH,
    TH_HARI,
    TH_HARO,
    TH_HAS,
    TH_KAPPA,
    TH_RHO15,
    TH_THOUS,
    TH_TREF,
    TH_TSHAFT,
    TH_TSUP,
)

NFP = dispatch.N_FILM_PARAMS
THERMAL_STATE_NAMES = ("dT_inner", "dT_outer", "dT_ring")  # one FRB's temperature rises above the supply (K)
T_SCALE = 100.0  # K: the scale of the temperature margins (t_max - T) / T_SCALE a model's monitor gives


@njit(cache=True, fastmath=False, inline="always")
def films_at_core(p, o_fi, o_fo, o, dti, dto, dtr, fl):
    """The films' packed parameters (from p[o_fi:], p[o_fo:]) at the temperature rises dti, dto, dtr (K)
    of the thermal block p[o:] into fl (2 N_FILM_PARAMS: inner, outer): (T_inner, T_outer, T_ring (C),
    d ln mu_inner / dT, d ln mu_outer / dT). Any model with thermal films (one FRB's blocks)."""
    for k in range(NFP):
        fl[k] = p[o_fi + k]
        fl[NFP + k] = p[o_fo + k]
    ts = p[o + TH_TSUP]
    ti, to, tr = ts + dti, ts + dto, ts + dtr
    mu_i, dli = thermal_block.oil_viscosity(p, o, ti)
    mu_o, dlo = thermal_block.oil_viscosity(p, o, to)
    fl[dispatch.P_MU] = mu_i
    fl[NFP + dispatch.P_MU] = mu_o
    if p[o + TH_GROWTH] != 0.0:  # the clearances grow, and each film's mean radius R + C / 2 with them
        d = tr - p[o + TH_TREF]
        dci = p[o + TH_CI_SLOPE] * d + p[o + TH_CI_OFF]
        dco = p[o + TH_CO_SLOPE] * d + p[o + TH_CO_OFF]
        fl[dispatch.P_C] += dci
        fl[dispatch.P_R] += 0.5 * dci
        fl[NFP + dispatch.P_C] += dco
        fl[NFP + dispatch.P_R] += 0.5 * dco
    return ti, to, tr, dli, dlo


@njit(cache=True, fastmath=False, inline="always")
def flow(fl, f, eps, V, dps):
    """Film f's flow (m^3/s): side leakage 2 R L C V plus the supply-pressure flow (frbfast.thermal)."""
    C, L, R, mu = fl[f + dispatch.P_C], fl[f + dispatch.P_L], fl[f + dispatch.P_R], fl[f + dispatch.P_MU]
    return 2.0 * R * L * C * V + 2.0 * math.pi * R * C * C * C * dps * (1.0 + 1.5 * eps * eps) / (3.0 * mu * L)


@njit(cache=True, fastmath=False, inline="always")
def film_speed(fl, f, dx, dy, vx, vy, w_in, w_out):
    """(eps, V) of film f at a relative state (as the film evaluation forms them)."""
    C = fl[f + dispatch.P_C]
    wb = dispatch.wedge_speed(w_in, w_out, int(fl[f + dispatch.P_WEDGE]))
    ux = (vx + dy * wb) / C
    uy = (vy - dx * wb) / C
    return math.hypot(dx, dy) / C, math.hypot(ux, uy)


@njit(cache=True, fastmath=False, inline="always")
def heat_core(p, o, fl, xs, ys, vxs, vys, xr, yr, vxr, vyr, wr, ws, ti, to, tr, fxi, fyi, tin_i, tout_i, fxo, fyo, tin_o):
    """The heat balances of one FRB (thermal block p[o:], films fl, journal (xs, ys, vxs, vys), ring (xr,
    yr, vxr, vyr, wr), shaft speed ws): (dT_inner/dt, dT_outer/dt, dT_ring/dt (K/s), P_inner, P_outer (W),
    Q_inner, Q_outer (m^3/s), G_inner, G_outer (W/K), C_inner, C_outer (J/K)) from the films' forces on
    their inner bodies (fx, fy: pressure + drag as the loads carry them) and torques (module docstring)."""
    dvx, dvy = vxs - vxr, vys - vyr
    p_in = -(tin_i * ws + tout_i * wr) - (fxi * dvx + fyi * dvy)
    p_out = -tin_o * wr - (fxo * vxr + fyo * vyr)
    eps_i, V_i = film_speed(fl, 0, xs - xr, ys - yr, dvx, dvy, ws, wr)
    eps_o, V_o = film_speed(fl, NFP, xr, yr, vxr, vyr, wr, 0.0)
    dps = p[o + TH_DPS]
    q_i = flow(fl, 0, eps_i, V_i, dps)
    q_o = flow(fl, NFP, eps_o, V_o, dps)
    rcp_i = p[o + TH_RHO15] * (1.0 - p[o + TH_BETA] * (ti - 15.0)) * p[o + TH_CP]
    rcp_o = p[o + TH_RHO15] * (1.0 - p[o + TH_BETA] * (to - 15.0)) * p[o + TH_CP]
    k = p[o + TH_KAPPA]
    mix = 2.0 * (1.0 - k) / (1.0 + k)
    g_i, g_o = mix * rcp_i * q_i, mix * rcp_o * q_o
    c_i = rcp_i * 2.0 * math.pi * fl[dispatch.P_R] * fl[dispatch.P_L] * fl[dispatch.P_C]
    c_o = rcp_o * 2.0 * math.pi * fl[NFP + dispatch.P_R] * fl[NFP + dispatch.P_L] * fl[NFP + dispatch.P_C]
    ts = p[o + TH_TSUP]
    to_ring = p[o + TH_HARI] * (ti - tr)
    from_ring = p[o + TH_HARO] * (tr - to)
    d_i = (p_in - g_i * (ti - ts) - p[o + TH_HAS] * (ti - p[o + TH_TSHAFT]) - to_ring) / c_i
    d_o = (p_out - g_o * (to - ts) - p[o + TH_HAH] * (to - p[o + TH_THOUS]) + from_ring) / c_o
    d_r = (to_ring - from_ring) / p[o + TH_CRING]
    return d_i, d_o, d_r, p_in, p_out, q_i, q_o, g_i, g_o, c_i, c_o


@njit(cache=True, fastmath=False, inline="always")
def thermal_rows(J, p, o, fl, i_t, h, dli, dlo):
    """The heat balances' own rows of one FRB into J: its temperatures at states i_t, i_t + 1, i_t + 2
    (inner film, outer film, ring); h the :func:`heat_core` tuple at this state."""
    hs, hri, hro, hh, cr = p[o + TH_HAS], p[o + TH_HARI], p[o + TH_HARO], p[o + TH_HAH], p[o + TH_CRING]
    p_i, p_o, g_i, g_o, c_i, c_o = h[3], h[4], h[7], h[8], h[9], h[10]
    J[i_t, i_t] = (p_i * dli - g_i - hs - hri) / c_i
    J[i_t, i_t + 2] = hri / c_i
    J[i_t + 1, i_t + 1] = (p_o * dlo - g_o - hro - hh) / c_o
    J[i_t + 1, i_t + 2] = hro / c_o
    J[i_t + 2, i_t] = hri / cr
    J[i_t + 2, i_t + 1] = hro / cr
    J[i_t + 2, i_t + 2] = -(hri + hro) / cr


# thermal outputs along a run: per film
(H_T, H_MU, H_POWER, H_FLOW, H_TO_OIL, H_C) = range(6)
N_H = 6


@njit(cache=True, fastmath=False, inline="always")
def thermal_row(r, t_c, mu, power, flow, to_oil, c):
    r[H_T], r[H_MU], r[H_POWER], r[H_FLOW], r[H_TO_OIL], r[H_C] = t_c, mu, power, flow, to_oil, c
