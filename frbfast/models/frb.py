"""One floating ring bearing: couples its two films and its ring to any rotor's bearing DOF.

The rotor supplies the journal's position, velocity and speed at the bearing; this module
returns the force on the journal, the force on the ring and the torque on the ring [B.21]:

    journal:  F_s = F_inner + D_inner                       (pressure + drag, on the inner body)
    ring:     F_r = -(F_inner + D_inner) + F_outer + D_outer
    ring:     T_r = T_outer-body(inner film) + T_inner-body(outer film)     [2.13]-[2.14]

The inner film lies between the shaft (inner body) and the ring; the outer film between the
ring (inner body) and the fixed housing. Gravity and unbalance belong to the rotor model.
"""

import functools
from collections import namedtuple

import numpy as np
from numba import njit

from ..film import dispatch
from ..film.dispatch import FilmMotion
from ..numba_cache import own_name
from ..stack import stack_empty

# loads
L_FXS, L_FYS, L_FXR, L_FYR, L_TR = range(5)
N_LOADS = 5

BearingState = namedtuple("BearingState", ("x_s", "y_s", "vx_s", "vy_s", "w_s", "x_r", "y_r", "vx_r", "vy_r", "w_r"))
BearingState.__doc__ = """What one FRB's loads depend on: the journal's position (m, housing frame) and velocity (m/s)
at the bearing and its speed (rad/s), and the ring's position, velocity and speed. Build it in compiled code
with :func:`state_at` (from a model's state vector) or directly; from Python with floats."""


@njit(cache=True, fastmath=False, inline="always")
def state_at(y, idx, w_s):
    """The :class:`BearingState` of a model's state vector y: idx the state indices of the journal's (x, y,
    vx, vy) and the ring's (x, y, vx, vy, w) in that order (N_INPUTS of them), w_s the shaft speed."""
    return BearingState(y[idx[0]], y[idx[1]], y[idx[2]], y[idx[3]], w_s, y[idx[4]], y[idx[5]], y[idx[6]], y[idx[7]], y[idx[8]])


@njit(cache=True, fastmath=False)
def frb_loads(fi, fo, tmeta, tdata, drag, st, loads, oi, oo, pressures, method):
    """Loads of one FRB in the state ``st`` (a :class:`BearingState`) into ``loads`` (N_LOADS); film outputs
    into ``oi`` (inner), ``oo`` (outer), their peak pressures only if ``pressures`` (a right-hand side needs
    none).

    fi, fo the films' packed parameters. drag: include the traction forces (True) or only the torques
    (False). ``method``: the films' METHOD_* code (a model passes it as a compile-time constant:
    :func:`frbfast.film.dispatch.film_core`; both films of a run share it).
    """
    dispatch.film_core(fi, tmeta, tdata, inner_motion(st), oi, pressures, method)
    dispatch.film_core(fo, tmeta, tdata, outer_motion(st), oo, pressures, method)
    loads_of_films(oi, oo, drag, loads)


@njit(cache=True, fastmath=False, inline="always")
def inner_motion(st):
    """The inner film's :class:`frbfast.film.dispatch.FilmMotion` in the state ``st`` (a :class:`BearingState`):
    the journal relative to the ring, the journal's and the ring's speeds."""
    return FilmMotion(st.x_s - st.x_r, st.y_s - st.y_r, st.vx_s - st.vx_r, st.vy_s - st.vy_r, st.w_s, st.w_r)


@njit(cache=True, fastmath=False, inline="always")
def outer_motion(st):
    """The outer film's :class:`frbfast.film.dispatch.FilmMotion` in the state ``st``: the ring in the housing,
    the ring's speed and the housing's (0)."""
    return FilmMotion(st.x_r, st.y_r, st.vx_r, st.vy_r, st.w_r, 0.0)


@njit(cache=True, fastmath=False, inline="always")
def loads_of_films(oi, oo, drag, loads):
    """The FRB loads [B.21] from the inner film's and the outer film's outputs (module docstring)
    into ``loads``."""
    ld = loads_tuple(oi, oo, drag)
    for r in range(N_LOADS):
        loads[r] = ld[r]


@njit(cache=True, fastmath=False, inline="always")
def loads_tuple(oi, oo, drag):
    """The FRB loads [B.21] as a tuple (L_FXS..L_TR) from the film outputs oi, oo (arrays or
    tuples indexed by the O_* constants)."""
    fxs = oi[dispatch.O_FX]
    fys = oi[dispatch.O_FY]
    fxr = oo[dispatch.O_FX]
    fyr = oo[dispatch.O_FY]
    if drag:
        fxs += oi[dispatch.O_DX]
        fys += oi[dispatch.O_DY]
        fxr += oo[dispatch.O_DX]
        fyr += oo[dispatch.O_DY]
    return fxs, fys, fxr - fxs, fyr - fys, oi[dispatch.O_TOUT] + oo[dispatch.O_TIN]


@njit(cache=True, fastmath=False)
def outputs_along(fi, fo, tmeta, tdata, drag, ws, y, idx, method):
    """Film outputs of one FRB along a trajectory: (m, 2, N_OUT) for the inner and the outer film.

    ws (m,) shaft speed (rad/s) at each sample; y (m, n_state) the states; idx (9,) the state
    indices of the journal's and the ring's (x, y, vx, vy) and the ring speed (:func:`state_at`);
    ``method`` the films' METHOD_* code (:func:`frb_loads`).
    """
    m = ws.size
    res = np.empty((m, 2, dispatch.N_OUT))
    ld = np.empty(N_LOADS)
    for i in range(m):
        frb_loads(fi, fo, tmeta, tdata, drag, state_at(y[i], idx, ws[i]), ld, res[i, 0], res[i, 1], bool(True), method)
    return res


# inputs of frb_loads that the loads depend on, in argument order (ws is prescribed by the rotor)
(I_XS, I_YS, I_VXS, I_VYS, I_XR, I_YR, I_VXR, I_VYR, I_WR) = range(9)
N_INPUTS = 9
_N_OUT = dispatch.N_OUT  # (module constants: stack_empty needs literal sizes)
_N_SCRATCH = 2 * dispatch.N_OUT + 4 * 6


@njit(cache=True, fastmath=False)
def _film_columns(fp, tmeta, tdata, q, steps, base, dout, method):
    """Forward differences of one film's outputs in its inputs q = (dx, dy, vx, vy, w_in, w_out):
    dout[k, j] = d out_k / d q_j for the inputs j with steps[j] > 0 (others left untouched)."""
    sc = np.empty(dispatch.N_OUT + 6)
    pert = sc[: dispatch.N_OUT]
    qq = sc[dispatch.N_OUT :]
    for j in range(6):
        qq[j] = q[j]
    for j in range(6):
        h = steps[j]
        if h <= 0.0:
            continue
        qq[j] = q[j] + h
        h = qq[j] - q[j]
        dispatch.film_loads(fp, tmeta, tdata, dispatch.motion_of(qq), pert, method)
        for k in range(dispatch.N_OUT):
            dout[k, j] = (pert[k] - base[k]) / h
        qq[j] = q[j]


@njit(cache=True, fastmath=False)
def _film_derivatives(fp, tmeta, tdata, q, steps, base, dout, rhs_values, method):
    """One film's d out / d q: analytic from the table where it applies, else forward differences.
    base gets the film's load outputs; rhs_values: exactly those of :func:`film_loads` (the
    exact solver's in the cells the table's validity map flags), else the spline's may do."""
    code = dispatch.film_jacobian(fp, tmeta, tdata, dispatch.motion_of(q), base, dout, method)
    if code != dispatch.JAC_NONE:
        if rhs_values and code == dispatch.JAC_TABLE_SPLINE_VALUES:
            dispatch.film_loads(fp, tmeta, tdata, dispatch.motion_of(q), base, method)
        return
    dispatch.film_loads(fp, tmeta, tdata, dispatch.motion_of(q), base, method)
    _film_columns(fp, tmeta, tdata, q, steps, base, dout, method)


@njit(cache=True, fastmath=False, inline="always")
def _film_load_columns(d, j, drag):
    """(d F_x / d q_j, d F_y / d q_j) of one film's pressure force (+ drag) from its derivative
    rows d (d[k][j] = d out_k / d q_j, :func:`frbfast.film.dispatch.film_jacobian_core`'s layout)."""
    if drag:
        return d[dispatch.O_FX][j] + d[dispatch.O_DX][j], d[dispatch.O_FY][j] + d[dispatch.O_DY][j]
    return d[dispatch.O_FX][j], d[dispatch.O_FY][j]


@njit(cache=True, fastmath=False)
def load_rows(di, do, drag):
    """d loads / d inputs of one FRB as a tuple of rows (L_FXS..L_TR; columns in N_INPUTS
    order) from the inner film's and the outer film's derivative rows (tuples, see
    :func:`_film_load_columns`). The inner film's inputs 0..3 are relative (shaft minus ring:
    + for the shaft's inputs, - for the ring's), its input 5 the ring speed; the outer film's
    inputs are the ring's own; F_r = -(F_inner + D_inner) + F_outer + D_outer."""
    a0, b0 = _film_load_columns(di, 0, drag)
    a1, b1 = _film_load_columns(di, 1, drag)
    a2, b2 = _film_load_columns(di, 2, drag)
    a3, b3 = _film_load_columns(di, 3, drag)
    a5, b5 = _film_load_columns(di, 5, drag)
    c0, e0 = _film_load_columns(do, 0, drag)
    c1, e1 = _film_load_columns(do, 1, drag)
    c2, e2 = _film_load_columns(do, 2, drag)
    c3, e3 = _film_load_columns(do, 3, drag)
    c4, e4 = _film_load_columns(do, 4, drag)
    ti, to = di[dispatch.O_TOUT], do[dispatch.O_TIN]
    return (
        (a0, a1, a2, a3, -a0, -a1, -a2, -a3, a5),
        (b0, b1, b2, b3, -b0, -b1, -b2, -b3, b5),
        (-a0, -a1, -a2, -a3, c0 + a0, c1 + a1, c2 + a2, c3 + a3, c4 - a5),
        (-b0, -b1, -b2, -b3, e0 + b0, e1 + b1, e2 + b2, e3 + b3, e4 - b5),
        (ti[0], ti[1], ti[2], ti[3], to[0] - ti[0], to[1] - ti[1], to[2] - ti[2], to[3] - ti[3], ti[5] + to[4]),
    )


@njit(cache=True, fastmath=False)
def _derivative_rows(d):
    """The load-output rows k < N_LOAD_OUT of a film's derivative array d (N_OUT, 6) as tuples
    (the layout :func:`load_rows` takes)."""
    return (
        (d[0, 0], d[0, 1], d[0, 2], d[0, 3], d[0, 4], d[0, 5]),
        (d[1, 0], d[1, 1], d[1, 2], d[1, 3], d[1, 4], d[1, 5]),
        (d[2, 0], d[2, 1], d[2, 2], d[2, 3], d[2, 4], d[2, 5]),
        (d[3, 0], d[3, 1], d[3, 2], d[3, 3], d[3, 4], d[3, 5]),
        (d[4, 0], d[4, 1], d[4, 2], d[4, 3], d[4, 4], d[4, 5]),
        (d[5, 0], d[5, 1], d[5, 2], d[5, 3], d[5, 4], d[5, 5]),
    )


@njit(cache=True, fastmath=False, inline="always")
def frb_load_jacobian_core(fi, o_i, fo, o_o, tmeta, tdata, drag, st, I, dI, method):
    """The loads [B.21] and d loads / d inputs of one FRB from the table's spline: (code, loads, dL)
    as tuples, loads[l] in L_FXS..L_TR order and dL[l][k] in N_INPUTS order
    (:func:`frb_load_jacobian`'s layout). code (:func:`frbfast.film.dispatch.film_jacobian_core`'s):
    JAC_TABLE where the spline serves both films; JAC_TABLE_SPLINE_VALUES where the validity map sends
    a film's state to the exact solver (dL holds the spline's derivatives, the loads the spline's values:
    a caller takes the right-hand side's values from :func:`frb_loads`); JAC_NONE (zeros) where the
    table does not apply to a film (a centred film, one beyond the table's eccentricity, V = 0, a method
    without a table): the caller differences.

    The films' parameters are fi[o_i:], fo[o_o:] (offsets into a packed vector, see
    :func:`frbfast.film.dispatch.film_jacobian_core`), st the :class:`BearingState`; I, dI are scratch for the table. The inner
    film sees (xs - xr, ys - yr, vxs - vxr, vys - vyr, ws, wr), the outer film (xr, yr, vxr, vyr,
    wr, 0): a relative input enters the shaft's inputs with +, the ring's with -. ``method``: the films'
    METHOD_* code (:func:`frb_loads`).
    """
    ci, oi, di = dispatch.film_jacobian_core(fi, int(o_i), tmeta, tdata, inner_motion(st), I, dI, method)
    co, oo, do = dispatch.film_jacobian_core(fo, int(o_o), tmeta, tdata, outer_motion(st), I, dI, method)
    z9 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    if ci == dispatch.JAC_NONE or co == dispatch.JAC_NONE:
        return dispatch.JAC_NONE, (0.0, 0.0, 0.0, 0.0, 0.0), (z9, z9, z9, z9, z9)
    code = dispatch.JAC_TABLE if ci == dispatch.JAC_TABLE and co == dispatch.JAC_TABLE else dispatch.JAC_TABLE_SPLINE_VALUES
    return code, loads_tuple(oi, oo, drag), load_rows(di, do, drag)


@njit(cache=True, fastmath=False)
def frb_load_jacobian(fi, fo, tmeta, tdata, drag, st, steps, dL, loads, want_loads, method):
    """d loads / d inputs (N_LOADS, N_INPUTS), film by film; if want_loads, also the loads
    themselves into ``loads`` (N_LOADS), equal to :func:`frb_loads`' to rounding (the fused
    right-hand side and Jacobian of a model).

    Film by film (a model's fast path is :func:`frb_load_jacobian_core`; inlining it here too
    measured 96 s instead of 68 s for the cold start): each film's derivatives in its own inputs
    come from the table's B-spline derivatives
    (:func:`frbfast.film.dispatch.film_jacobian`, one table evaluation per film) or, where that does
    not apply (exact or rectangle film, a centred film, V = 0), from forward differences in its
    five varying inputs (relative position and velocity, ring speed): 6 film evaluations.
    ``steps`` (N_INPUTS) are the difference steps of the inputs; a relative input (shaft minus
    ring) uses the larger of its two steps. The chain rule is exact: the inner film sees
    (xs - xr, ys - yr, vxs - vxr, vys - vyr, ws, wr), the outer film (xr, yr, vxr, vyr, wr, 0).
    ``method``: the films' METHOD_* code (:func:`frb_loads`).
    """
    # Scratch: on the stack (scratch passed in measured 170 ns slower per call: the compiler must
    # assume it may alias dL and the loads; fresh heap arrays cost an allocation each), views by
    # indexing (a reshape would call numba's reshape helper at every evaluation)
    sc = stack_empty(_N_SCRATCH)
    dd = stack_empty((2, _N_OUT, 6))
    sc[:] = 0.0
    dd[:] = 0.0
    oi = sc[0 : dispatch.N_OUT]
    oo = sc[dispatch.N_OUT : 2 * dispatch.N_OUT]
    v = sc[2 * dispatch.N_OUT : 2 * dispatch.N_OUT + 24]
    qi, qo, hi, ho = v[0:6], v[6:12], v[12:18], v[18:24]
    qi[0], qi[1], qi[2], qi[3], qi[4], qi[5] = inner_motion(st)
    qo[0], qo[1], qo[2], qo[3], qo[4], qo[5] = outer_motion(st)
    hi[0], hi[1] = max(steps[I_XS], steps[I_XR]), max(steps[I_YS], steps[I_YR])
    hi[2], hi[3] = max(steps[I_VXS], steps[I_VXR]), max(steps[I_VYS], steps[I_VYR])
    hi[4], hi[5] = 0.0, steps[I_WR]
    ho[0], ho[1], ho[2], ho[3], ho[4], ho[5] = steps[I_XR], steps[I_YR], steps[I_VXR], steps[I_VYR], steps[I_WR], 0.0
    di = dd[0]
    do = dd[1]
    _film_derivatives(fi, tmeta, tdata, qi, hi, oi, di, want_loads, method)
    _film_derivatives(fo, tmeta, tdata, qo, ho, oo, do, want_loads, method)
    if want_loads:
        loads_of_films(oi, oo, drag, loads)
    rows = load_rows(_derivative_rows(di), _derivative_rows(do), drag)
    for r in range(N_LOADS):
        row = rows[r]
        dr = dL[r]
        for k in range(N_INPUTS):
            dr[k] = row[k]


FRBCalls = namedtuple("FRBCalls", ("loads", "load_jacobian"))
FRBCalls.__doc__ = """:func:`frb_loads` and :func:`frb_load_jacobian` for calls from Python, without their ``method``
argument: the film method of :func:`calls_for` is a compile-time constant in them."""


@functools.cache
def calls_for(method):
    """The :class:`FRBCalls` of the films' METHOD_* code ``method``: what Python calls (the steady
    operating point, the linearised bearings), so that a call compiles that method's film kernel alone, as a
    model's functions do (:func:`frbfast.film.dispatch.calls_for`)."""
    method = int(method)

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def loads(fi, fo, tmeta, tdata, drag, st, ld, oi, oo, pressures):
        """:func:`frb_loads` of this method."""
        frb_loads(fi, fo, tmeta, tdata, drag, st, ld, oi, oo, pressures, method)

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def load_jacobian(fi, fo, tmeta, tdata, drag, st, steps, dL, ld, want_loads):
        """:func:`frb_load_jacobian` of this method."""
        frb_load_jacobian(fi, fo, tmeta, tdata, drag, st, steps, dL, ld, want_loads, method)

    return FRBCalls(loads, load_jacobian)
