"""Point-mass shaft on one floating ring bearing with thermal films (docs/frb-model.md section 11).

State (12): the point mass's nine (:mod:`frbfast.models.point_mass`: shaft and ring centres (m), their
velocities (m/s), the ring speed (rad/s)), then the mean temperature of the inner film, of the outer film
and of the ring, each as its rise above the oil supply temperature (K): dT_inner, dT_outer, dT_ring.
The films' viscosities (and, with thermal growth, their clearances) follow these temperatures; the
equations of motion are the point mass's. The temperatures obey the lumped balance of
:mod:`frbfast.thermal` with the heat capacities of the oil in each film and of the ring:

    rho c_p (2 pi R L C)_f dT_f/dt = P_f - G_f (T_f - T_supply) - sum_s h_s A_s (T_f - T_s)
    m_r c_r dT_ring/dt = h A_ring,inner (T_inner - T_ring) + h A_ring,outer (T_outer - T_ring)

with the film's power from the same film evaluation, now with the bodies' translation too,

    P_inner = -(T_shaft w_s + T_ring,inner w_r) - F_inner . (v_s - v_r),   P_outer = -T_ring,outer w_r - F_outer . v_r

(F the film's force on its inner body, pressure plus drag when drag is on), and G_f = 2 rho c_p Q_f
(1 - kappa) / (1 + kappa) from the film's flow Q_f = 2 R L C V + 2 pi R C^3 dp_s (1 + 1.5 eps^2) / (3 mu L),
V its squeeze-and-wedge speed. At a steady state this is :func:`frbfast.thermal.steady_state`'s balance.

Where the table's spline serves both films, the Jacobian is the point mass's fused table path at the
films' current viscosities, with the loads' temperature columns as their viscosity scaling (a film's forces
and torques are proportional to mu at a fixed lambda), the heat balances' own rows and their powers'
dependence on the motion (their flows' is left out: it steers Newton's iteration only, never the
right-hand side); elsewhere forward differences of the right-hand side, and film by film for the films
without a table (their heat balances' dependence on the motion left out). The oil must
stay inside its range: the monitor stops a run whose film would pass the oil's t_max_c.
"""

import functools
import math

import numpy as np
from numba import njit

from ..film import dispatch
from ..film.exact import N_INTEGRALS
from ..film.table_kernel import N_META as tk_n_meta
from ..numba_cache import own_name
from ..stack import stack_empty
from . import contract, frb, thermal_block
from . import point_mass as pm
from .thermal_films import N_H, T_SCALE, THERMAL_STATE_NAMES, films_at_core, heat_core, thermal_row, thermal_rows
from .thermal_block import TH_BETA, TH_CP, TH_RHO15, TH_TMAX, TH_TSUP

X_S, Y_S, X_R, Y_R, VX_S, VY_S, VX_R, VY_R, W_R = (pm.X_S, pm.Y_S, pm.X_R, pm.Y_R, pm.VX_S, pm.VY_S, pm.VX_R, pm.VY_R, pm.W_R)
T_INNER, T_OUTER, T_RING = 9, 10, 11  # the films' and the ring's temperature rises (K), after the point mass's state
STATE_NAMES = contract.FRB_STATES + THERMAL_STATE_NAMES
N_STATE = 12
N_KINEMATIC = 4
JAC_WRITES_RHS = True
N_MARGIN = 4  # 1 - eps of both films, then (t_max - T) / T_SCALE of both films
NFP = dispatch.N_FILM_PARAMS
_NFL = 2 * dispatch.N_FILM_PARAMS  # both films' parameters (a module constant: stack_empty needs a literal size)
N_WORK = pm.N_WORK


@njit(cache=True, fastmath=False, inline="always")
def thermal_offset(p):
    """Where the thermal block starts in a packed parameter vector (after the speed profile)."""
    return pm.P_PROF + 3 * int(p[pm.P_NK])


@njit(cache=True, fastmath=False, inline="always")
def films_at(p, y, fl):
    """:func:`films_at_core` of the point mass's films at its state's temperatures y[9:12]."""
    return films_at_core(p, pm.P_FI, pm.P_FO, thermal_offset(p), y[T_INNER], y[T_OUTER], y[T_RING], fl)


@njit(cache=True, fastmath=False, inline="always")
def heat(p, fl, y, ws, ti, to, tr, fxi, fyi, tin_i, tout_i, fxo, fyo, tin_o):
    """:func:`heat_core` of the point mass's FRB at its state y."""
    o = thermal_offset(p)
    xs, ys, vxs, vys = y[X_S], y[Y_S], y[VX_S], y[VY_S]
    xr, yr, vxr, vyr, wr = y[X_R], y[Y_R], y[VX_R], y[VY_R], y[W_R]
    return heat_core(p, o, fl, xs, ys, vxs, vys, xr, yr, vxr, vyr, wr, ws, ti, to, tr, fxi, fyi, tin_i, tout_i, fxo, fyo, tin_o)


# ------------------------------------------------------------------- integrator-facing functions


@njit(cache=True, fastmath=False, inline="always")
def _fill(J, p, y, ws, ti, to, tr, dli, dlo, fl, ld, dL, tin_i, tout_i, tin_o, f0):
    """J from the FRB load derivatives dL (rows L_FXS..L_TR, columns in frb_loads' input order), the
    loads ld, and the heat balances; f0[9:12] the heat balances' rates."""
    n = N_STATE
    for i in range(n):
        for j in range(n):
            J[i, j] = 0.0
    for i in range(4):
        J[i, i + 4] = 1.0
    inv = (
        1.0 / p[pm.P_MP + pm.M_MS],
        1.0 / p[pm.P_MP + pm.M_MS],
        1.0 / p[pm.P_MP + pm.M_MR],
        1.0 / p[pm.P_MP + pm.M_MR],
        1.0 / p[pm.P_MP + pm.M_IR],
    )
    rows = (frb.L_FXS, frb.L_FYS, frb.L_FXR, frb.L_FYR, frb.L_TR)
    fxi, fyi = ld[rows[0]], ld[rows[1]]
    fxo, fyo = ld[rows[2]] + fxi, ld[rows[3]] + fyi
    inner = (fxi, fyi, -fxi, -fyi, tout_i)  # each film's share of the loads (F_r = -F_inner + F_outer)
    outer = (0.0, 0.0, fxo, fyo, tin_o)
    for r in range(5):
        row = dL[rows[r]]
        for k in range(frb.N_INPUTS):
            J[4 + r, pm.FRB_INPUT_STATE[k]] = row[k] * inv[r]
        J[4 + r, T_INNER] = inner[r] * dli * inv[r]
        J[4 + r, T_OUTER] = outer[r] * dlo * inv[r]
    h = heat(p, fl, y, ws, ti, to, tr, fxi, fyi, tin_i, tout_i, fxo, fyo, tin_o)
    f0[T_INNER], f0[T_OUTER], f0[T_RING] = h[0], h[1], h[2]
    thermal_rows(J, p, thermal_offset(p), fl, 9, h, dli, dlo)


@njit(cache=True, fastmath=False, inline="always")
def _power_rows(J, p, y, ws, fl, oi, di, oo, do, drag, ti, to):
    """The heat balances' rows in the mechanical states: d P_f / d state / C_f from the films' analytic
    derivative rows di, do (d out_k / d q_j, q the film's inputs; module docstring's P_f). The flows'
    dependence on the motion is left out (as in the film-by-film path, where these rows stay 0)."""
    o = thermal_offset(p)
    wr = y[W_R]
    rcp_i = p[o + TH_RHO15] * (1.0 - p[o + TH_BETA] * (ti - 15.0)) * p[o + TH_CP]
    rcp_o = p[o + TH_RHO15] * (1.0 - p[o + TH_BETA] * (to - 15.0)) * p[o + TH_CP]
    c_i = rcp_i * 2.0 * math.pi * fl[dispatch.P_R] * fl[dispatch.P_L] * fl[dispatch.P_C]
    c_o = rcp_o * 2.0 * math.pi * fl[NFP + dispatch.P_R] * fl[NFP + dispatch.P_L] * fl[NFP + dispatch.P_C]
    vx, vy = y[VX_S] - y[VX_R], y[VY_S] - y[VY_R]
    fx = oi[dispatch.O_FX] + (oi[dispatch.O_DX] if drag else 0.0)
    fy = oi[dispatch.O_FY] + (oi[dispatch.O_DY] if drag else 0.0)
    # inner film inputs: (xs - xr, ys - yr, vxs - vxr, vys - vyr, w_s, w_r)
    d0 = _dpower(di, 0, drag, ws, wr, vx, vy) / c_i
    d1 = _dpower(di, 1, drag, ws, wr, vx, vy) / c_i
    d2 = (_dpower(di, 2, drag, ws, wr, vx, vy) - fx) / c_i
    d3 = (_dpower(di, 3, drag, ws, wr, vx, vy) - fy) / c_i
    J[T_INNER, X_S], J[T_INNER, Y_S], J[T_INNER, VX_S], J[T_INNER, VY_S] = d0, d1, d2, d3
    J[T_INNER, X_R], J[T_INNER, Y_R], J[T_INNER, VX_R], J[T_INNER, VY_R] = -d0, -d1, -d2, -d3
    J[T_INNER, W_R] = (_dpower(di, 5, drag, ws, wr, vx, vy) - oi[dispatch.O_TOUT]) / c_i
    fx = oo[dispatch.O_FX] + (oo[dispatch.O_DX] if drag else 0.0)
    fy = oo[dispatch.O_FY] + (oo[dispatch.O_DY] if drag else 0.0)
    # outer film inputs: (xr, yr, vxr, vyr, w_r, 0)
    J[T_OUTER, X_R] = _dpower(do, 0, drag, wr, 0.0, y[VX_R], y[VY_R]) / c_o
    J[T_OUTER, Y_R] = _dpower(do, 1, drag, wr, 0.0, y[VX_R], y[VY_R]) / c_o
    J[T_OUTER, VX_R] = (_dpower(do, 2, drag, wr, 0.0, y[VX_R], y[VY_R]) - fx) / c_o
    J[T_OUTER, VY_R] = (_dpower(do, 3, drag, wr, 0.0, y[VX_R], y[VY_R]) - fy) / c_o
    J[T_OUTER, W_R] = (_dpower(do, 4, drag, wr, 0.0, y[VX_R], y[VY_R]) - oo[dispatch.O_TIN]) / c_o


@njit(cache=True, fastmath=False, inline="always")
def _dpower(d, j, drag, w_a, w_b, vx, vy):
    """The part of d P / d q_j from the outputs' derivatives d (film outputs' rows): P = -(T_in w_a +
    T_out w_b) - F . v at fixed speeds and velocities."""
    dfx = d[dispatch.O_FX][j] + (d[dispatch.O_DX][j] if drag else 0.0)
    dfy = d[dispatch.O_FY][j] + (d[dispatch.O_DY][j] if drag else 0.0)
    return -(d[dispatch.O_TIN][j] * w_a + d[dispatch.O_TOUT][j] * w_b) - dfx * vx - dfy * vy


@njit(cache=True, fastmath=False)
def _jac_film_by_film(t, y, f0, steps, p, tmeta, tdata, work, J, fl, ws, dws, beta, ti, to, tr, dli, dlo, drag, method):
    """The Jacobian and dy/dt through frb.frb_load_jacobian, film by film (forward differences of each film
    in its own inputs): the films without a table; the loads and the films' torques from one
    evaluation, rhs_packed's own."""
    st = np.empty(frb.N_INPUTS)
    for k in range(frb.N_INPUTS):
        st[k] = steps[pm.FRB_INPUT_STATE[k]]
    dL = np.empty((frb.N_LOADS, frb.N_INPUTS))
    ld = work[2 * dispatch.N_OUT : 2 * dispatch.N_OUT + frb.N_LOADS]
    fi, fo = fl[0:NFP], fl[NFP : 2 * NFP]
    frb.frb_load_jacobian(fi, fo, tmeta, tdata, drag, frb.state_at(y, pm.FRB_INPUT_STATE, ws), st, dL, ld, bool(False), method)
    oi = work[0 : dispatch.N_OUT]
    oo = work[dispatch.N_OUT : 2 * dispatch.N_OUT]
    frb.frb_loads(fi, fo, tmeta, tdata, drag, frb.state_at(y, pm.FRB_INPUT_STATE, ws), ld, oi, oo, bool(False), method)
    pm.equations_of_motion(y, p, ws, dws, beta, ld, f0)
    _fill(J, p, y, ws, ti, to, tr, dli, dlo, fl, ld, dL, oi[dispatch.O_TIN], oi[dispatch.O_TOUT], oo[dispatch.O_TIN], f0)


@njit(cache=True, fastmath=False)
def _rhs(t, y, p, tab, work, dydt, method):
    """dy/dt (module docstring) into dydt; ``method`` the films' METHOD_* code (a compile-time constant in
    :func:`compiled`'s functions)."""
    tmeta = tab[:tk_n_meta]
    tdata = tab[tk_n_meta:]
    ws, dws, beta = pm.shaft_speed_packed(p, t)
    fl = stack_empty(_NFL)
    ti, to, tr, dli, dlo = films_at(p, y, fl)
    oi = work[0 : dispatch.N_OUT]
    oo = work[dispatch.N_OUT : 2 * dispatch.N_OUT]
    ld = work[2 * dispatch.N_OUT : 2 * dispatch.N_OUT + frb.N_LOADS]
    drag = p[pm.P_MP + pm.M_DRAG] != 0.0
    st = frb.state_at(y, pm.FRB_INPUT_STATE, ws)
    frb.frb_loads(fl[0:NFP], fl[NFP : 2 * NFP], tmeta, tdata, drag, st, ld, oi, oo, bool(False), method)
    pm.equations_of_motion(y, p, ws, dws, beta, ld, dydt)
    fxi, fyi = ld[frb.L_FXS], ld[frb.L_FYS]
    fxo, fyo = ld[frb.L_FXR] + fxi, ld[frb.L_FYR] + fyi
    h = heat(p, fl, y, ws, ti, to, tr, fxi, fyi, oi[dispatch.O_TIN], oi[dispatch.O_TOUT], fxo, fyo, oo[dispatch.O_TIN])
    dydt[T_INNER], dydt[T_OUTER], dydt[T_RING] = h[0], h[1], h[2]


@njit(cache=True, fastmath=False)
def _jac_differences(t, y, f0, steps, p, tab, work, J, method):
    """The Jacobian by forward differences of :func:`_rhs` (dy/dt at (t, y) into f0; every row but the
    kinematic ones, which are exact, by differences in each state with the integrator's suggested steps):
    where the table's derivatives do not serve both films (a film centred, beyond the table's
    eccentricity, without squeeze-wedge speed, or in a cell whose values the exact solver gives)."""
    _rhs(t, y, p, tab, work, f0, method)
    yt = stack_empty(N_STATE)
    ft = stack_empty(N_STATE)
    for j in range(N_STATE):
        yt[j] = y[j]
    for j in range(N_STATE):
        yt[j] = y[j] + steps[j]
        h = yt[j] - y[j]
        _rhs(t, yt, p, tab, work, ft, method)
        for i in range(N_KINEMATIC, N_STATE):
            J[i, j] = (ft[i] - f0[i]) / h
        yt[j] = y[j]
    for i in range(N_KINEMATIC):
        for j in range(N_STATE):
            J[i, j] = 0.0
        J[i, i + N_KINEMATIC] = 1.0


@njit(cache=True, fastmath=False)
def monitor_packed(t, y, p, tab, work, out):
    """Margins 1 - eps of both films and (t_max - T) / T_SCALE of both films' temperatures; then, if out
    has room, the direction of each film's squeeze-wedge velocity (as the point mass's monitor)."""
    fl = stack_empty(_NFL)
    ti, to, tr, dli, dlo = films_at(p, y, fl)
    ws = pm.shaft_speed_packed(p, t)[0]
    o = thermal_offset(p)
    out[0] = 1.0 - math.hypot(y[X_S] - y[X_R], y[Y_S] - y[Y_R]) / fl[dispatch.P_C]
    out[1] = 1.0 - math.hypot(y[X_R], y[Y_R]) / fl[NFP + dispatch.P_C]
    out[2] = (p[o + TH_TMAX] - ti) / T_SCALE
    out[3] = (p[o + TH_TMAX] - to) / T_SCALE
    if out.size >= N_MARGIN + 4:
        wb = dispatch.wedge_speed(ws, y[W_R], int(fl[dispatch.P_WEDGE]))
        out[4] = (y[VX_S] - y[VX_R]) + (y[Y_S] - y[Y_R]) * wb
        out[5] = (y[VY_S] - y[VY_R]) - (y[X_S] - y[X_R]) * wb
        wb = dispatch.wedge_speed(y[W_R], 0.0, int(fl[NFP + dispatch.P_WEDGE]))
        out[6] = y[VX_R] + y[Y_R] * wb
        out[7] = y[VY_R] - y[X_R] * wb


def n_slow(case):
    """The temperatures (3) are slow states for full Newton (frbfast.integrate.radau's n_slow: left out
    of its coupled system, a factorisation of 15 unknowns instead of 24, each corrected on its own
    diagonal) where :func:`frbfast.models.thermal_block.temperatures_are_slow`; else 0 (all coupled)."""
    return 3 if thermal_block.temperatures_are_slow(case.frb) else 0


def state_atol(case):
    """Absolute tolerances per state: the case's atol for the point mass's nine, ATOL_TEMPERATURE_K for the
    temperatures (an atol in metres would ask the temperatures for 1e-10 K while they are near the supply's)."""
    return np.array([case.run.atol] * 9 + [thermal_block.ATOL_TEMPERATURE_K] * 3)


def n_margin(p):
    """Monitor margins: 1 - eps of the inner and the outer film, then their temperatures' to t_max."""
    return N_MARGIN


def margin_failure(k, y, p):
    """The text of a run stopped by margin k (None for the films' eccentricity margins 0, 1)."""
    if k < 2:
        return None
    o = int(thermal_offset(p))
    film = ("inner film (shaft in ring)", "outer film (ring in housing)")[k - 2]
    t = p[o + TH_TSUP] + y[9 + k - 2]
    return (
        f"the {film} reached {t:.1f} C, the oil's highest temperature (t_max_c = {p[o + TH_TMAX]:g} C): "
        "more oil flow, heat transfer or a cooler supply would be needed"
    )


def pack_params(case, film=None):
    """The point mass's parameter vector with the thermal block appended (:func:`frbfast.models.thermal_block.pack`)."""
    return np.concatenate([pm.pack_params(case, film), thermal_block.pack(case.frb)])


speed_profile = pm.speed_profile


# ------------------------------------------------------------------------------ along a run


@functools.cache
def compiled(method):
    """The functions of the films' METHOD_* code ``method`` (rhs, jac, film_outputs_along, thermal_along:
    :mod:`frbfast.models.contract`), each method's own, compiled when a run first needs it."""

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def rhs_packed(t, y, p, tab, work, dydt):
        """dy/dt (module docstring) in the integrator's signature (frbfast.integrate.common)."""
        _rhs(t, y, p, tab, work, dydt, method)

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def jac_table(t, y, f0, steps, p, tab, work, J):
        """d(dy/dt)/dy into J and dy/dt into f0 (a fused evaluation, module docstring): the table's analytic
        derivatives where both films are on the table's spline, else forward differences of the right-hand
        side (:func:`_jac_differences`)."""
        tmeta = tab[:tk_n_meta]
        tdata = tab[tk_n_meta:]
        ws, dws, beta = pm.shaft_speed_packed(p, t)
        fl = stack_empty(_NFL)
        ti, to, tr, dli, dlo = films_at(p, y, fl)
        drag = p[pm.P_MP + pm.M_DRAG] != 0.0
        I = stack_empty(N_INTEGRALS)
        dI = stack_empty((N_INTEGRALS, 3))
        st = frb.state_at(y, pm.FRB_INPUT_STATE, ws)
        ci, oi, di = dispatch.film_jacobian_core(fl, int(0), tmeta, tdata, frb.inner_motion(st), I, dI, method)
        co, oo, do = dispatch.film_jacobian_core(fl, int(NFP), tmeta, tdata, frb.outer_motion(st), I, dI, method)
        if ci == dispatch.JAC_TABLE and co == dispatch.JAC_TABLE:
            ld = frb.loads_tuple(oi, oo, drag)
            dL = frb.load_rows(di, do, drag)
            pm.equations_of_motion(y, p, ws, dws, beta, ld, f0)
            _fill(J, p, y, ws, ti, to, tr, dli, dlo, fl, ld, dL, oi[dispatch.O_TIN], oi[dispatch.O_TOUT], oo[dispatch.O_TIN], f0)
            _power_rows(J, p, y, ws, fl, oi, di, oo, do, drag, ti, to)
            return
        _jac_differences(t, y, f0, steps, p, tab, work, J, method)

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def jac_films(t, y, f0, steps, p, tab, work, J):
        """d(dy/dt)/dy into J and dy/dt into f0 film by film (:func:`_jac_film_by_film`): the films
        without a table (the exact solver, the rectangle rule)."""
        ws, dws, beta = pm.shaft_speed_packed(p, t)
        fl = stack_empty(_NFL)
        ti, to, tr, dli, dlo = films_at(p, y, fl)
        drag = p[pm.P_MP + pm.M_DRAG] != 0.0
        _jac_film_by_film(
            t, y, f0, steps, p, tab[:tk_n_meta], tab[tk_n_meta:], work, J, fl, ws, dws, beta, ti, to, tr, dli, dlo, drag, method
        )

    jac_packed = jac_table if method in (dispatch.METHOD_TABLE, dispatch.METHOD_FINITE) else jac_films

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def film_outputs_along(t, y, p, tab, k=0):
        """Film outputs along a trajectory at each sample's temperatures: (n, 2, N_OUT) and w_s (n)."""
        tmeta = tab[:tk_n_meta]
        tdata = tab[tk_n_meta:]
        ws = pm.shaft_speeds(pm.profile_of(p), t)
        drag = p[pm.P_MP + pm.M_DRAG] != 0.0
        m = ws.size
        res = np.empty((m, 2, dispatch.N_OUT))
        ld = np.empty(frb.N_LOADS)
        fl = np.empty(2 * NFP)
        for i in range(m):
            yi = y[i]
            films_at(p, yi, fl)
            st = frb.state_at(yi, pm.FRB_INPUT_STATE, ws[i])
            frb.frb_loads(fl[0:NFP], fl[NFP : 2 * NFP], tmeta, tdata, drag, st, ld, res[i, 0], res[i, 1], bool(True), method)
        return res, ws

    return rhs_packed, jac_packed, film_outputs_along, compiled_thermal_along(method)


@functools.cache
def compiled_thermal_along(method):
    """:func:`compiled`'s thermal_along for the films' METHOD_* code ``method``: the thermal outputs along a
    trajectory, compiled when a result first asks for them."""

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def thermal_along(t, y, p, tab, k=0):
        """Per sample and film (inner, outer): temperature (C), viscosity (Pa s), power (W), oil flow
        (m^3/s), heat carried off by the supply oil (W) and clearance (m): (n, 2, N_H); and the ring's
        temperature (C) (n). (k: the FRB, always 0 here.)"""
        tmeta = tab[:tk_n_meta]
        tdata = tab[tk_n_meta:]
        ws_all = pm.shaft_speeds(pm.profile_of(p), t)
        drag = p[pm.P_MP + pm.M_DRAG] != 0.0
        m = ws_all.size
        res = np.empty((m, 2, N_H))
        ring = np.empty(m)
        ld = np.empty(frb.N_LOADS)
        oi = np.empty(dispatch.N_OUT)
        oo = np.empty(dispatch.N_OUT)
        fl = np.empty(2 * NFP)
        o = thermal_offset(p)
        ts = p[o + TH_TSUP]
        for i in range(m):
            yi = y[i]
            ws = ws_all[i]
            ti, to, tr, dli, dlo = films_at(p, yi, fl)
            frb.frb_loads(
                fl[0:NFP],
                fl[NFP : 2 * NFP],
                tmeta,
                tdata,
                drag,
                frb.state_at(yi, pm.FRB_INPUT_STATE, ws),
                ld,
                oi,
                oo,
                bool(False),
                method,
            )
            fxi, fyi = ld[frb.L_FXS], ld[frb.L_FYS]
            h = heat(
                p,
                fl,
                yi,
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
            thermal_row(res[i, 0], ti, fl[dispatch.P_MU], h[3], h[5], h[7] * (ti - ts), fl[dispatch.P_C])
            thermal_row(res[i, 1], to, fl[NFP + dispatch.P_MU], h[4], h[6], h[8] * (to - ts), fl[NFP + dispatch.P_C])
            ring[i] = tr
        return res, ring

    return thermal_along


def build(case):
    """The :class:`frbfast.models.contract.Model` of a point-mass case with thermal films."""
    rhs_packed, jac_packed, film_outputs_along, thermal_along = compiled(contract.method_code(case))
    return contract.Model(
        name="point_mass_thermal",
        case=case,
        state_names=STATE_NAMES,
        layout=tuple(range(9)),
        rhs=rhs_packed,
        jac=jac_packed,
        monitor=monitor_packed,
        film_outputs_along=film_outputs_along,
        n_work=N_WORK,
        state_atol=state_atol(case),
        jac_writes_rhs=JAC_WRITES_RHS,
        kinematic_full=N_KINEMATIC,
        kinematic_simplified=0,
        slow_states=n_slow(case),
        n_frbs=1,
        thermal=True,
        pack_params=lambda film=None: pack_params(case, film),
        n_margin=n_margin,
        speed_profile=speed_profile,
        margin_failure=margin_failure,
        thermal_along=thermal_along,
    )
