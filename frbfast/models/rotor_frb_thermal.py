"""A rotor on floating ring bearings with thermal films (docs/frb-model.md section 11): the rotor model of
:mod:`frbfast.models.rotor_frb` with, for every FRB, the mean temperatures of its inner film, its outer
film and its ring as states (their rise above the oil supply temperature, K), appended after the rotor's
(for FRB k at n_rotor_state + 3 k + 0, 1, 2). Each FRB's films take their viscosities (and, with thermal
growth, clearances) from its own temperatures; its heat balances are the point mass's
(:func:`frbfast.models.thermal_films.heat_core`, one thermal block per FRB, its own ring's heat
capacity). The Jacobian is the rotor model's at the current viscosities, with the loads' temperature
columns (their viscosity scaling) and each FRB's heat balances' own rows; the balances' dependence on the
motion is left out (the rotors run the simplified Newton iteration, whose Jacobian steers only).
"""

import functools
import math

import numpy as np
from numba import njit

from ..film import dispatch
from ..film.table_kernel import N_META as tk_n_meta
from ..numba_cache import own_name
from ..stack import stack_empty
from . import contract, frb, thermal_block
from . import thermal_films
from . import rotor_frb as rf
from .rotor_frb import F_FI, F_FO, F_IR, F_MR, N_FRB_PARAMS, frb_block, frb_states, block_offsets

NFP = dispatch.N_FILM_PARAMS
_NFL = 2 * dispatch.N_FILM_PARAMS  # a module constant: stack_empty needs a literal size
N_WORK = rf.N_WORK
n_kinematic = rf.n_kinematic
speed_profile = rf.speed_profile


@njit(cache=True, fastmath=False, inline="always")
def _n_rotor_state(p):
    """States of the rotor model (before the temperatures): 2 (n + 2 n_frb) + n_frb."""
    n = int(p[rf.H_N])
    nf = int(p[rf.H_NF])
    return 2 * (n + 2 * nf) + nf


@njit(cache=True, fastmath=False, inline="always")
def _thermal_offset(p, k):
    """Where FRB k's thermal block starts: after the rotor model's parameters."""
    n, nf, op, oK, oD, oG, ov, oc = block_offsets(p)
    return oc + 2 * nf * n + k * thermal_block.N_TH


@njit(cache=True, fastmath=False, inline="always")
def _films(p, y, k, fl):
    """FRB k's films at its temperatures into fl; (T_inner, T_outer, T_ring, d ln mu_i/dT, d ln mu_o/dT)."""
    ob = rf.N_HEAD + k * N_FRB_PARAMS
    i_t = _n_rotor_state(p) + 3 * k
    return thermal_films.films_at_core(p, ob + F_FI, ob + F_FO, _thermal_offset(p, k), y[i_t], y[i_t + 1], y[i_t + 2], fl)


@njit(cache=True, fastmath=False, inline="always")
def _heat(p, y, k, fl, ws, ti, to, tr, ld, oi, oo):
    """FRB k's heat balances (thermal_films.heat_core's tuple) from its loads ld and film outputs oi, oo."""
    ix, iy, xr, yr, vxr, vyr, wr, m = frb_states(p, k)
    fxi, fyi = ld[frb.L_FXS], ld[frb.L_FYS]
    return thermal_films.heat_core(
        p,
        _thermal_offset(p, k),
        fl,
        y[ix],
        y[iy],
        y[m + ix],
        y[m + iy],
        y[xr],
        y[yr],
        y[vxr],
        y[vyr],
        y[wr],
        ws,
        ti,
        to,
        tr,
        fxi,
        fyi,
        oi[dispatch.O_TIN],
        oi[dispatch.O_TOUT],
        ld[frb.L_FXR] + fxi,
        ld[frb.L_FYR] + fyi,
        oo[dispatch.O_TIN],
    )


@njit(cache=True, fastmath=False)
def monitor_packed(t, y, p, tab, work, out):
    """Margins 1 - eps of both films of every FRB (out[:2 n_frb], as the rotor model's), then each FRB's
    films' (t_max - T) / T_SCALE (out[2 n_frb:4 n_frb]); then, if out has room, the squeeze-wedge velocity
    directions of every film."""
    nf = int(p[rf.H_NF])
    ws = rf.shaft_speed(rf.profile_view(p), t)[0]
    fl = stack_empty(_NFL)
    for k in range(nf):
        ti, to, tr, dli, dlo = _films(p, y, k, fl)
        ix, iy, xr, yr, vxr, vyr, wr, m = frb_states(p, k)
        out[2 * k] = 1.0 - math.hypot(y[ix] - y[xr], y[iy] - y[yr]) / fl[dispatch.P_C]
        out[2 * k + 1] = 1.0 - math.hypot(y[xr], y[yr]) / fl[NFP + dispatch.P_C]
        tmax = p[_thermal_offset(p, k) + thermal_block.TH_TMAX]
        out[2 * nf + 2 * k] = (tmax - ti) / thermal_films.T_SCALE
        out[2 * nf + 2 * k + 1] = (tmax - to) / thermal_films.T_SCALE
        if out.size >= 4 * nf + 4 * nf:
            o = 4 * nf + 4 * k
            wb = dispatch.wedge_speed(ws, y[wr], int(fl[dispatch.P_WEDGE]))
            out[o] = (y[m + ix] - y[vxr]) + (y[iy] - y[yr]) * wb
            out[o + 1] = (y[m + iy] - y[vyr]) - (y[ix] - y[xr]) * wb
            wb = dispatch.wedge_speed(y[wr], 0.0, int(fl[NFP + dispatch.P_WEDGE]))
            out[o + 2] = y[vxr] + y[yr] * wb
            out[o + 3] = y[vyr] - y[xr] * wb


def n_margin(p):
    """Monitor margins: 1 - eps of both films of every FRB, then their temperatures' to t_max."""
    return 4 * int(p[rf.H_NF])


def margin_failure(k, y, p):
    """The text of a run stopped by margin k (None for the films' eccentricity margins)."""
    nf = int(p[rf.H_NF])
    if k < 2 * nf:
        return None
    b, f = divmod(k - 2 * nf, 2)
    o = int(_thermal_offset(p, b))
    t = p[o + thermal_block.TH_TSUP] + y[int(_n_rotor_state(p)) + 3 * b + f]
    film = ("inner film (shaft in ring)", "outer film (ring in housing)")[f]
    return (
        f"FRB {b + 1}'s {film} reached {t:.1f} C, the oil's highest temperature (t_max_c = "
        f"{p[o + thermal_block.TH_TMAX]:g} C): more oil flow, heat transfer or a cooler supply would be needed"
    )


def state_names(case):
    """The rotor model's state names, then each FRB's dT_inner, dT_outer, dT_ring (K above the supply)."""
    nf = len(case.frbs)
    tag = (lambda k: f"{k + 1}") if nf > 1 else (lambda k: "")
    return tuple(case.state_names()) + tuple(f"{s}{tag(k)}" for k in range(nf) for s in thermal_films.THERMAL_STATE_NAMES)


def state_atol(case):
    """The case's atol for the rotor's states, ATOL_TEMPERATURE_K for the temperatures."""
    n0 = 2 * (case.rotor.n + 2 * len(case.frbs)) + len(case.frbs)
    return np.array([case.run.atol] * n0 + [thermal_block.ATOL_TEMPERATURE_K] * (3 * len(case.frbs)))


def pack_params(case, film=None):
    """The rotor model's parameter vector with each FRB's thermal block appended."""
    if film is not None:
        case = case.with_options(film=film)
    return np.concatenate([rf.pack_params(case)] + [thermal_block.pack(c) for c in case.frbs])


@functools.cache
def compiled(method):
    """The functions of the films' METHOD_* code ``method`` (rhs, jac, film_outputs_along, thermal_along:
    :mod:`frbfast.models.contract`), each method's own, compiled when a run first needs it."""

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def rhs_packed(t, y, p, tab, work, dydt):
        """dy/dt (module docstring) in the integrator's signature (frbfast.integrate.common)."""
        tmeta = tab[:tk_n_meta]
        tdata = tab[tk_n_meta:]
        oi = work[0 : dispatch.N_OUT]
        oo = work[dispatch.N_OUT : 2 * dispatch.N_OUT]
        ld = work[2 * dispatch.N_OUT : 2 * dispatch.N_OUT + frb.N_LOADS]
        ws = rf.rotor_rows(t, y, p, dydt)
        fl = stack_empty(_NFL)
        n0 = _n_rotor_state(p)
        for k in range(int(p[rf.H_NF])):
            ti, to, tr, dli, dlo = _films(p, y, k, fl)
            rf.frb_rows(k, y, p, tmeta, tdata, fl[0:NFP], fl[NFP:_NFL], ws, ld, oi, oo, dydt, method)
            h = _heat(p, y, k, fl, ws, ti, to, tr, ld, oi, oo)
            dydt[n0 + 3 * k], dydt[n0 + 3 * k + 1], dydt[n0 + 3 * k + 2] = h[0], h[1], h[2]

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def jac_packed(t, y, f0, steps, p, tab, work, J):
        """The rotor model's Jacobian at the films' current viscosities, the loads' temperature columns and
        each FRB's heat balances' own rows (module docstring)."""
        tmeta = tab[:tk_n_meta]
        tdata = tab[tk_n_meta:]
        ws = rf.jac_rotor_rows(t, y, p, J)
        st = np.empty(frb.N_INPUTS)
        dL = np.empty((frb.N_LOADS, frb.N_INPUTS))
        ld = np.empty(frb.N_LOADS)
        idx = np.empty(frb.N_INPUTS, dtype=np.int64)
        oi = work[0 : dispatch.N_OUT]
        oo = work[dispatch.N_OUT : 2 * dispatch.N_OUT]
        fl = stack_empty(_NFL)
        n, nf, op, oK, oD, oG, ov, oc = block_offsets(p)
        m = n + 2 * nf
        n0 = _n_rotor_state(p)
        drag = p[rf.H_DRAG] != 0.0
        for k in range(nf):
            ti, to, tr, dli, dlo = _films(p, y, k, fl)
            fi, fo = fl[0:NFP], fl[NFP:_NFL]
            rf.jac_frb_rows(k, y, p, tmeta, tdata, fi, fo, ws, steps, st, dL, ld, idx, J, method)
            b = frb_block(p, k)
            ix, iy, xr, yr, vxr, vyr, wr, _ = frb_states(p, k)
            bs = frb.BearingState(y[ix], y[iy], y[m + ix], y[m + iy], ws, y[xr], y[yr], y[vxr], y[vyr], y[wr])
            frb.frb_loads(fi, fo, tmeta, tdata, drag, bs, ld, oi, oo, bool(False), method)
            it = n0 + 3 * k
            fxi, fyi = ld[frb.L_FXS], ld[frb.L_FYS]
            fxo, fyo = ld[frb.L_FXR] + fxi, ld[frb.L_FYR] + fyi
            cxo = oc + 2 * k * n
            for i in range(n):  # the journal's loads scale with the inner film's viscosity
                J[m + i, it] += (fxi * p[cxo + i] + fyi * p[cxo + n + i]) * dli
            mr, ir = b[F_MR], b[F_IR]
            J[vxr, it] += -fxi * dli / mr
            J[vyr, it] += -fyi * dli / mr
            J[wr, it] += oi[dispatch.O_TOUT] * dli / ir
            J[vxr, it + 1] += fxo * dlo / mr
            J[vyr, it + 1] += fyo * dlo / mr
            J[wr, it + 1] += oo[dispatch.O_TIN] * dlo / ir
            h = _heat(p, y, k, fl, ws, ti, to, tr, ld, oi, oo)
            thermal_films.thermal_rows(J, p, _thermal_offset(p, k), fl, it, h, dli, dlo)

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def film_outputs_along(t, y, p, tab, k=0):
        """Film outputs of FRB k along a trajectory at its temperatures: (n, 2, N_OUT), and w_s (n)."""
        tmeta = tab[:tk_n_meta]
        tdata = tab[tk_n_meta:]
        ws = rf.shaft_speeds(rf.profile_view(p), t)
        ix, iy, xr, yr, vxr, vyr, wr, m = frb_states(p, k)
        res = np.empty((ws.size, 2, dispatch.N_OUT))
        ld = np.empty(frb.N_LOADS)
        fl = np.empty(_NFL)
        drag = p[rf.H_DRAG] != 0.0
        for i in range(ws.size):
            yi = y[i]
            _films(p, yi, k, fl)
            st = frb.BearingState(yi[ix], yi[iy], yi[m + ix], yi[m + iy], ws[i], yi[xr], yi[yr], yi[vxr], yi[vyr], yi[wr])
            frb.frb_loads(fl[0:NFP], fl[NFP:_NFL], tmeta, tdata, drag, st, ld, res[i, 0], res[i, 1], bool(True), method)
        return res, ws

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def thermal_along(t, y, p, tab, k=0):
        """FRB k's thermal outputs along a trajectory, as :func:`frbfast.models.point_mass_thermal.thermal_along`."""
        tmeta = tab[:tk_n_meta]
        tdata = tab[tk_n_meta:]
        ws_all = rf.shaft_speeds(rf.profile_view(p), t)
        ix, iy, xr, yr, vxr, vyr, wr, m = frb_states(p, k)
        res = np.empty((ws_all.size, 2, thermal_films.N_H))
        ring = np.empty(ws_all.size)
        ld = np.empty(frb.N_LOADS)
        oi = np.empty(dispatch.N_OUT)
        oo = np.empty(dispatch.N_OUT)
        fl = np.empty(_NFL)
        drag = p[rf.H_DRAG] != 0.0
        ts = p[_thermal_offset(p, k) + thermal_block.TH_TSUP]
        for i in range(ws_all.size):
            yi = y[i]
            ws = ws_all[i]
            ti, to, tr, dli, dlo = _films(p, yi, k, fl)
            st = frb.BearingState(yi[ix], yi[iy], yi[m + ix], yi[m + iy], ws, yi[xr], yi[yr], yi[vxr], yi[vyr], yi[wr])
            frb.frb_loads(fl[0:NFP], fl[NFP:_NFL], tmeta, tdata, drag, st, ld, oi, oo, bool(False), method)
            h = _heat(p, yi, k, fl, ws, ti, to, tr, ld, oi, oo)
            thermal_films.thermal_row(res[i, 0], ti, fl[dispatch.P_MU], h[3], h[5], h[7] * (ti - ts), fl[dispatch.P_C])
            thermal_films.thermal_row(
                res[i, 1], to, fl[NFP + dispatch.P_MU], h[4], h[6], h[8] * (to - ts), fl[NFP + dispatch.P_C]
            )
            ring[i] = tr
        return res, ring

    return rhs_packed, jac_packed, film_outputs_along, thermal_along


def build(case):
    """The :class:`frbfast.models.contract.Model` of a rotor case with thermal films."""
    n_kin = n_kinematic(case)
    rhs_packed, jac_packed, film_outputs_along, thermal_along = compiled(contract.method_code(case))
    return contract.Model(
        name="rotor_frb_thermal",
        case=case,
        state_names=state_names(case),
        layout=tuple(case.layout),
        rhs=rhs_packed,
        jac=jac_packed,
        monitor=monitor_packed,
        film_outputs_along=film_outputs_along,
        n_work=N_WORK,
        state_atol=state_atol(case),
        jac_writes_rhs=False,
        kinematic_full=n_kin,
        kinematic_simplified=n_kin,
        slow_states=0,
        n_frbs=len(case.frbs),
        thermal=True,
        pack_params=lambda film=None: pack_params(case, film),
        n_margin=n_margin,
        speed_profile=speed_profile,
        margin_failure=margin_failure,
        thermal_along=thermal_along,
    )
