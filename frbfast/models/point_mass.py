"""Point-mass shaft on one floating ring bearing (docs/frb-model.md section 5, thesis [2.7]-[2.9], [2.20]).

State (9): y = (x_s, y_s, x_r, y_r, vx_s, vy_s, vx_r, vy_r, w_r): shaft and ring centres (m,
housing frame, x down), their velocities (m/s) and the ring speed (rad/s). The shaft speed
w_s(t) is prescribed by the speed profile.

    m_s a_s = F_s + m_s g e_x + U(t)
    m_r a_r = F_r + m_r g e_x
    I_r w_r' = T_r

with the FRB loads of :mod:`frbfast.models.frb` and the unbalance force [2.4], [B.25]-[B.27]

    U = (m r) w_s^2 (cos beta, sin beta) - k (m r) w_s' (-sin beta, cos beta),   beta = int w_s dt,

k = 1 with the run-up (tangential) term, 0 without. (The sign follows from the shaft having
to accelerate the unbalance mass along its circle: the tangential reaction opposes w_s'.)
"""

import functools
import math

import numpy as np
from numba import njit

from ..film import dispatch
from ..film import packing
from ..film.exact import N_INTEGRALS
from ..film.table_kernel import N_META as tk_n_meta
from ..numba_cache import own_name
from ..stack import stack_empty
from . import contract, frb

N_STATE = 9
X_S, Y_S, X_R, Y_R, VX_S, VY_S, VX_R, VY_R, W_R = range(N_STATE)  # the state by name (contract.FRB_STATES)
N_KINEMATIC = 4  # y[0:4]' = y[4:8] exactly (the integrator's full Newton eliminates these rows)
JAC_WRITES_RHS = True  # jac_packed also writes dy/dt into its f0 argument (the integrator's use_jac = 2)
# packed model parameters
M_MS, M_MR, M_IR, M_G, M_UNB, M_UNBT, M_DRAG = range(7)
N_MODEL_PARAMS = 7


@njit(cache=True, fastmath=False, inline="always")
def _speed_at(tk, ot, wk, ow, bk, ob, n, t):
    """(w_s, w_s', beta) at time t from a piecewise-linear profile of n knots: knot times
    tk[ot + i] (s), speeds wk[ow + i] (rad/s), angles bk[ob + i] (rad), beta = int w_s dt:
    linear w_s, quadratic beta on each interval, constant speed after the last knot."""
    t_last = tk[ot + n - 1]
    if t >= t_last:
        w = wk[ow + n - 1]
        return w, 0.0, bk[ob + n - 1] + w * (t - t_last)
    if t <= 0.0:
        return wk[ow], 0.0, wk[ow] * t
    lo = 0  # the interval [tk[lo], tk[lo + 1]) that holds t
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if tk[ot + mid] <= t:
            lo = mid
        else:
            hi = mid
    dt = t - tk[ot + lo]
    a = (wk[ow + lo + 1] - wk[ow + lo]) / (tk[ot + lo + 1] - tk[ot + lo])
    return wk[ow + lo] + a * dt, a, bk[ob + lo] + wk[ow + lo] * dt + 0.5 * a * dt * dt


@njit(cache=True, fastmath=False)
def shaft_speed(prof, t):
    """(w_s, w_s', beta) at time t from the packed piecewise-linear profile (3, n) (or its three
    rows as a tuple: knot times in s, w_s in rad/s, beta in rad)."""
    return _speed_at(prof[0], 0, prof[1], 0, prof[2], 0, prof[0].size, t)


@njit(cache=True, fastmath=False, inline="always")
def shaft_speed_packed(p, t):
    """:func:`shaft_speed` of the profile inside a flat parameter vector, read by offset (no
    views: each would cost two atomic reference-count operations per call)."""
    nk = int(p[P_NK])
    return _speed_at(p, P_PROF, p, P_PROF + nk, p, P_PROF + 2 * nk, nk, t)


@njit(cache=True, fastmath=False)
def shaft_speeds(prof, t):
    """w_s (rad/s) at the times t (s) of a packed profile: :func:`shaft_speed` along an array."""
    ws = np.empty(t.size)
    for i in range(t.size):
        ws[i] = shaft_speed(prof, t[i])[0]
    return ws


@njit(cache=True, fastmath=False)
def rhs(t, y, mp, fi, fo, prof, tmeta, tdata, dydt, work, method):
    """dy/dt of the point-mass model; ``work`` is a scratch array of length >= 2 N_OUT + N_LOADS;
    ``method`` the films' METHOD_* code (:func:`frbfast.models.frb.frb_loads`)."""
    ws, dws, beta = shaft_speed(prof, t)
    oi = work[0 : dispatch.N_OUT]
    oo = work[dispatch.N_OUT : 2 * dispatch.N_OUT]
    ld = work[2 * dispatch.N_OUT : 2 * dispatch.N_OUT + frb.N_LOADS]
    frb.frb_loads(fi, fo, tmeta, tdata, mp[M_DRAG] != 0.0, frb.state_at(y, FRB_INPUT_STATE, ws), ld, oi, oo, bool(False), method)
    equations_of_motion(y, mp, ws, dws, beta, ld, dydt)


@njit(cache=True, fastmath=False, inline="always")
def equations_of_motion(y, mp, ws, dws, beta, ld, dydt):
    """dy/dt from the FRB loads ``ld`` and the shaft speed (w_s, w_s', beta) (module docstring)."""
    ms = mp[M_MS]
    mr = mp[M_MR]
    g = mp[M_G]
    mu = mp[M_UNB]
    cb = math.cos(beta)
    sb = math.sin(beta)
    ux = mu * ws * ws * cb + mp[M_UNBT] * mu * dws * sb
    uy = mu * ws * ws * sb - mp[M_UNBT] * mu * dws * cb
    dydt[X_S] = y[VX_S]
    dydt[Y_S] = y[VY_S]
    dydt[X_R] = y[VX_R]
    dydt[Y_R] = y[VY_R]
    dydt[VX_S] = (ld[frb.L_FXS] + ux) / ms + g
    dydt[VY_S] = (ld[frb.L_FYS] + uy) / ms
    dydt[VX_R] = ld[frb.L_FXR] / mr + g
    dydt[VY_R] = ld[frb.L_FYR] / mr
    dydt[W_R] = ld[frb.L_TR] / mp[M_IR]


N_WORK = 2 * dispatch.N_OUT + frb.N_LOADS


def pack(case):
    """Packed arrays (mp, fi, fo, prof) of a :class:`frbfast.params.PointMassCase`."""
    mp = np.zeros(N_MODEL_PARAMS)
    mp[M_MS] = case.shaft.m_shaft
    mp[M_MR] = case.frb.ring.m_ring
    mp[M_IR] = case.frb.ring.spin_inertia  # infinite for a locked ring: w_r' = T_r / inf = 0 exactly
    mp[M_G] = case.gravity
    mp[M_UNB] = case.shaft.unbalance_kgm
    mp[M_UNBT] = 1.0 if case.shaft.unbalance_tangential else 0.0
    mp[M_DRAG] = 1.0 if case.drag else 0.0
    offsets = packing.finite_offsets([case.frb.geometry], case.options, case.run.film)[0]
    fi, fo = packing.frb_films(
        case.frb.geometry, case.options, method=case.run.film, n_points=case.run.rectangle_points, finite_offsets=offsets
    )
    return mp, fi, fo, case.run.speed.packed()


# ------------------------------------------------------------- integrator-facing functions
# p = [model (7) | inner film (11) | outer film (11) | n_knots | profile t, w, beta (3 n_knots)]
P_MP, P_FI, P_FO, P_NK, P_PROF = (
    0,
    N_MODEL_PARAMS,
    N_MODEL_PARAMS + dispatch.N_FILM_PARAMS,
    N_MODEL_PARAMS + 2 * dispatch.N_FILM_PARAMS,
    N_MODEL_PARAMS + 2 * dispatch.N_FILM_PARAMS + 1,
)
N_MARGIN = 2  # 1 - eps_inner, 1 - eps_outer


def pack_params(case, film=None):
    """One flat parameter vector for :func:`rhs_packed` (film: override the case's film method)."""
    if film is not None:
        case = case.with_options(film=film)
    mp, fi, fo, prof = pack(case)
    return np.concatenate([mp, fi, fo, [prof.shape[1]], prof.ravel()])


@njit(cache=True, fastmath=False, inline="always")
def profile_of(p):
    """The packed speed profile inside a flat parameter vector: its rows (knot times, w_s, beta)
    as three views (what :func:`shaft_speed` takes, like the (3, n_knots) array; a reshape here
    would call numba's reshape helper at every evaluation)."""
    nk = int(p[P_NK])
    a = P_PROF
    return p[a : a + nk], p[a + nk : a + 2 * nk], p[a + 2 * nk : a + 3 * nk]


@njit(cache=True, fastmath=False, inline="always")
def _unpack(p, tab):
    return (p[P_MP:P_FI], p[P_FI:P_FO], p[P_FO:P_NK], profile_of(p), tab[:tk_n_meta], tab[tk_n_meta:])


# state index of each frb_loads input (x_s, y_s, vx_s, vy_s, x_r, y_r, vx_r, vy_r, w_r)
FRB_INPUT_STATE = (X_S, Y_S, VX_S, VY_S, X_R, Y_R, VX_R, VY_R, W_R)


@njit(cache=True, fastmath=False, inline="always")
def _jacobian_rows(p, dL, J):
    """J from the FRB load derivatives dL (rows L_FXS..L_TR, columns in frb_loads' input order):
    kinematic rows 0..3, load rows 4..8 divided by the masses and the ring's inertia."""
    for i in range(4):
        Ji = J[i]
        for j in range(N_STATE):
            Ji[j] = 0.0
        Ji[i + 4] = 1.0
    inv = (1.0 / p[P_MP + M_MS], 1.0 / p[P_MP + M_MS], 1.0 / p[P_MP + M_MR], 1.0 / p[P_MP + M_MR], 1.0 / p[P_MP + M_IR])
    rows = (frb.L_FXS, frb.L_FYS, frb.L_FXR, frb.L_FYR, frb.L_TR)
    # state rows 4..8 (every column written: the FRB inputs cover all 9 states)
    for r in range(5):
        row = dL[rows[r]]
        for k in range(frb.N_INPUTS):
            J[4 + r, FRB_INPUT_STATE[k]] = row[k] * inv[r]


@njit(cache=True, fastmath=False)
def _jac_film_by_film(t, y, f0, steps, p, tab, work, J, method):
    """The Jacobian and dy/dt through :func:`frbfast.models.frb.frb_load_jacobian`, film by film (forward
    differences of each film in its own inputs): the Jacobian of the films without a table (the exact
    solver, the rectangle rule)."""
    mp, fi, fo, prof, tmeta, tdata = _unpack(p, tab)
    ws, dws, beta = shaft_speed(prof, t)
    st = np.empty(frb.N_INPUTS)
    for k in range(frb.N_INPUTS):
        st[k] = steps[FRB_INPUT_STATE[k]]
    dL = np.empty((frb.N_LOADS, frb.N_INPUTS))
    ld = work[2 * dispatch.N_OUT : 2 * dispatch.N_OUT + frb.N_LOADS]
    frb.frb_load_jacobian(
        fi, fo, tmeta, tdata, mp[M_DRAG] != 0.0, frb.state_at(y, FRB_INPUT_STATE, ws), st, dL, ld, bool(True), method
    )
    equations_of_motion(y, mp, ws, dws, beta, ld, f0)
    _jacobian_rows(p, dL, J)


@njit(cache=True, fastmath=False)
def _rhs_into(t, y, p, tab, work, dydt, method):
    """:func:`rhs` of a packed parameter vector and table: the right-hand side, and the Jacobian's calls of
    it (a function of its own, so that the Jacobian's fast path creates no views, which cost
    reference-count operations on every call)."""
    mp, fi, fo, prof, tmeta, tdata = _unpack(p, tab)
    rhs(t, y, mp, fi, fo, prof, tmeta, tdata, dydt, work, method)


@njit(cache=True, fastmath=False)
def _jac_differences(t, y, f0, steps, p, tab, work, J, method):
    """The Jacobian by forward differences of :func:`rhs`: dy/dt at (t, y) into f0, the load rows
    4..8 of J by differences in each state with the integrator's suggested steps (``steps``), the
    kinematic rows exact. Where the table's derivatives do not serve: a model's function of its own,
    so that what it adds to a first run's compiling is the right-hand side it calls, compiled already."""
    _rhs_into(t, y, p, tab, work, f0, method)
    yt = stack_empty(N_STATE)
    ft = stack_empty(N_STATE)
    for j in range(N_STATE):
        yt[j] = y[j]
    for j in range(N_STATE):
        yt[j] = y[j] + steps[j]
        h = yt[j] - y[j]
        _rhs_into(t, yt, p, tab, work, ft, method)
        for i in range(N_KINEMATIC, N_STATE):
            J[i, j] = (ft[i] - f0[i]) / h
        yt[j] = y[j]
    for i in range(N_KINEMATIC):
        for j in range(N_STATE):
            J[i, j] = 0.0
        J[i, i + N_KINEMATIC] = 1.0


@njit(cache=True, fastmath=False)
def monitor_packed(t, y, p, tab, work, out):
    """Margins 1 - eps of both films; then, if out has room, the direction of each film's
    squeeze-wedge velocity u (its reversal is where the literal-thesis shear jumps)."""
    mp, fi, fo, prof, tmeta, tdata = _unpack(p, tab)
    ws = shaft_speed(prof, t)[0]
    out[0] = 1.0 - math.hypot(y[X_S] - y[X_R], y[Y_S] - y[Y_R]) / fi[dispatch.P_C]
    out[1] = 1.0 - math.hypot(y[X_R], y[Y_R]) / fo[dispatch.P_C]
    if out.size >= N_MARGIN + 4:
        wb = dispatch.wedge_speed(ws, y[W_R], int(fi[dispatch.P_WEDGE]))
        out[2] = (y[VX_S] - y[VX_R]) + (y[Y_S] - y[Y_R]) * wb
        out[3] = (y[VY_S] - y[VY_R]) - (y[X_S] - y[X_R]) * wb
        wb = dispatch.wedge_speed(y[W_R], 0.0, int(fo[dispatch.P_WEDGE]))
        out[4] = y[VX_R] + y[Y_R] * wb
        out[5] = y[VY_R] - y[X_R] * wb


def n_margin(p):
    """Monitor margins (1 - eps of the inner and the outer film)."""
    return N_MARGIN


@functools.cache
def compiled(method):
    """The integrator-facing functions (rhs, jac, film_outputs_along) of the films' METHOD_* code
    ``method`` (:mod:`frbfast.models.contract`): each method's own, compiled when a run
    first needs it, with only that method's film kernel in it."""

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def rhs_packed(t, y, p, tab, work, dydt):
        """:func:`rhs` in the integrator's signature (see frbfast.integrate.common)."""
        _rhs_into(t, y, p, tab, work, dydt, method)

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def jac_table(t, y, f0, steps, p, tab, work, J):
        """d(dy/dt)/dy of :func:`rhs` into J, and dy/dt itself into f0 (a fused evaluation: the
        table's derivatives come with its values). Kinematic rows exact, load rows from
        :func:`frbfast.models.frb.frb_load_jacobian_core` where the table's spline serves both films
        (the films' parameters read from p by offset, the results kept in registers, the table's
        scratch on the stack: no allocation per call), dy/dt from :func:`rhs` where the validity map
        asks for the exact solver's values; where the table does not apply (a film centred, beyond
        the table's eccentricity or without squeeze-wedge speed) forward differences of the
        right-hand side (:func:`_jac_differences`)."""
        tmeta = tab[:tk_n_meta]
        tdata = tab[tk_n_meta:]
        ws, dws, beta = shaft_speed_packed(p, t)
        I = stack_empty(N_INTEGRALS)  # the table's values and derivatives: stack scratch
        dI = stack_empty((N_INTEGRALS, 3))
        code, ld, dL = frb.frb_load_jacobian_core(
            p, int(P_FI), p, int(P_FO), tmeta, tdata, p[P_MP + M_DRAG] != 0.0, frb.state_at(y, FRB_INPUT_STATE, ws), I, dI, method
        )
        if code == dispatch.JAC_NONE:
            _jac_differences(t, y, f0, steps, p, tab, work, J, method)
            return
        if code == dispatch.JAC_TABLE:
            equations_of_motion(y, p, ws, dws, beta, ld, f0)  # the model parameters lead p (P_MP = 0)
        else:  # the exact solver's values where the validity map asks for them
            _rhs_into(t, y, p, tab, work, f0, method)
        _jacobian_rows(p, dL, J)

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def jac_films(t, y, f0, steps, p, tab, work, J):
        """d(dy/dt)/dy of :func:`rhs` into J and dy/dt into f0, film by film (:func:`_jac_film_by_film`):
        the exact solver's and the rectangle rule's films, which have no table derivatives."""
        _jac_film_by_film(t, y, f0, steps, p, tab, work, J, method)

    jac_packed = jac_table if method in (dispatch.METHOD_TABLE, dispatch.METHOD_FINITE) else jac_films

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def film_outputs_along(t, y, p, tab, k=0):
        """Film outputs along a trajectory: (n, 2, N_OUT) for the inner and outer film, and w_s (n)
        (k: the FRB, always 0 here)."""
        mp, fi, fo, prof, tmeta, tdata = _unpack(p, tab)
        ws = shaft_speeds(prof, t)
        idx = np.array(FRB_INPUT_STATE)
        return frb.outputs_along(fi, fo, tmeta, tdata, mp[M_DRAG] != 0.0, ws, y, idx, method), ws

    return rhs_packed, jac_packed, film_outputs_along


def speed_profile(p):
    """The packed speed profile (3, n_knots) of a parameter vector (Python side)."""
    nk = int(p[P_NK])
    return p[P_PROF : P_PROF + 3 * nk].reshape((3, nk))


def build(case):
    """The :class:`frbfast.models.contract.Model` of a point-mass case (isothermal films)."""
    rhs_packed, jac_packed, film_outputs_along = compiled(contract.method_code(case))
    return contract.Model(
        name="point_mass",
        case=case,
        state_names=contract.FRB_STATES,
        layout=tuple(range(N_STATE)),
        rhs=rhs_packed,
        jac=jac_packed,
        monitor=monitor_packed,
        film_outputs_along=film_outputs_along,
        n_work=N_WORK,
        state_atol=np.full(N_STATE, case.run.atol),
        jac_writes_rhs=JAC_WRITES_RHS,
        kinematic_full=N_KINEMATIC,
        kinematic_simplified=0,
        slow_states=0,
        n_frbs=1,
        thermal=False,
        pack_params=lambda film=None: pack_params(case, film),
        n_margin=n_margin,
        speed_profile=speed_profile,
    )
