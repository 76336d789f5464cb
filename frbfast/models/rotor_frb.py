"""A finite-element (or any matrix) rotor on one or more floating ring bearings, compiled.

The rotor (:class:`frbfast.models.beam.Rotor`, full or Craig-Bampton reduced) is linear; FRB k
(:mod:`frbfast.models.frb`) acts on its journal DOF (ix_k, iy_k) and on its own ring:

    M q'' + (D + w_s G) q' + K q = g f_g + U(t) + sum_k B_k F_s,k(q_b,k, q_b,k', ring k)
    m_r,k a_r,k = F_r,k + m_r,k g e_x,    I_r,k w_r,k' = T_r,k

with f_g the rotor's gravity load vector, U the unbalance loads (u w_s^2 (cos b, sin b) -
k u w_s' (-sin b, cos b) on each DOF's share u of the unbalance, thesis [2.4]) and B_k the
journal's x and y columns. State, positions first and their velocities in the same order (the
integrator eliminates these m = n + 2 n_frb kinematic rows, :func:`n_kinematic`):

    y = (q (n), per FRB x_r, y_r | q' (n), per FRB vx_r, vy_r | per FRB w_r).

The integrator sees the same three functions as for the point-mass model (``rhs_packed``,
``jac_packed``, ``monitor_packed``); M^-1 is applied once when packing, so a right-hand side
costs four n x n products plus two films per FRB.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace

import numpy as np
from numba import njit

from .. import params
from ..film import dispatch, packing
from ..film.table_kernel import N_META as tk_n_meta
from ..numba_cache import own_name
from . import beam, contract, frb
from .point_mass import shaft_speed, shaft_speeds

# p = [header | per FRB: ix, iy, m_r, I_r, inner film, outer film | profile | M^-1 K, M^-1 D, M^-1 G |
#      M^-1 g f_g, M^-1 u_x, M^-1 u_y | per FRB: M^-1 B_k (x, y columns)]
H_N, H_NF, H_G, H_UNBT, H_DRAG, H_NK = range(6)
N_HEAD = 6
F_IX, F_IY, F_MR, F_IR = range(4)
F_FI = 4
F_FO = F_FI + dispatch.N_FILM_PARAMS
N_FRB_PARAMS = F_FO + dispatch.N_FILM_PARAMS
N_WORK = 2 * dispatch.N_OUT + frb.N_LOADS


CASE_OPTIONS = ("options", "drag", "gravity", "unbalance_tangential")  # a rotor case's own, beside its run
RUN_OPTIONS = ("run",) + CASE_OPTIONS  # what every FRB of a rotor case shares


def run_options_of(shared):
    """{RUN_OPTIONS: value} of a :class:`frbfast.params.Shared` record or of a
    :class:`frbfast.params.PointMassCase`: what the FRBs of a rotor case share."""
    return {k: getattr(shared, k) for k in RUN_OPTIONS}


@dataclass(frozen=True)
class RotorCase:
    """A rotor case: the assembled rotor, one :class:`frbfast.params.FRB` per ``rotor.bearings``
    entry (``frbs``: geometry, ring, oil), and what every FRB shares: the run (``run``, a
    :class:`frbfast.params.RunSettings`: speed profile, tolerances, output interval, film method),
    the film formulation ``options``, ``drag``, ``gravity`` (m/s^2) and the unbalance's run-up
    term ``unbalance_tangential`` (:func:`run_options_of` gives them from a spec's shared keys)."""

    name: str
    rotor: beam.Rotor
    frbs: tuple
    run: params.RunSettings
    options: params.FilmOptions
    drag: bool
    gravity: float
    unbalance_tangential: bool
    notes: tuple = ()
    unbalance_scale: float = 1.0  # multiplies the rotor's unbalance vectors (kg m per unit)
    spec: object = None  # the spec it was built from (rotor_case.build, beam_case.from_spec), what run stores record

    def __post_init__(self):
        object.__setattr__(self, "frbs", tuple(self.frbs))
        if not self.frbs or not all(isinstance(f, params.FRB) for f in self.frbs):
            raise params.ParameterError(f"frbs = {self.frbs!r}: expected one frbfast.params.FRB or more")
        if len(self.frbs) != len(self.rotor.bearings):
            raise params.ParameterError(
                f"rotor {self.rotor.description!r}: {len(self.rotor.bearings)} bearing journals but "
                f"{len(self.frbs)} FRBs; give one FRB per journal"
            )
        params.check_bool("unbalance_tangential", self.unbalance_tangential)
        params.check_case_options(self)

    def with_options(self, **changes):
        """The case with shared options changed: its run (``run``, or its fields by name,
        :data:`frbfast.params.RUN_SETTINGS`: ``rtol``, ``film``, ...) or its own
        (CASE_OPTIONS); the spec it was built from follows, so the case stays one record."""
        allowed = ("run",) + params.RUN_SETTINGS + CASE_OPTIONS
        bad = [k for k in changes if k not in allowed]
        if bad:
            raise params.ParameterError(f"{bad[0]!r}: not a run option of a rotor case; allowed {', '.join(allowed)}")
        run, rest = params.split_changes(self, changes)
        return replace(self, spec=self._spec_with(changes), run=run, **rest)

    def _spec_with(self, changes):
        """The spec with the same changes to its shared keys."""
        if self.spec is None:
            return None
        return replace(self.spec, shared=self.spec.shared.with_options(**changes))

    def describe(self):
        """The formulation recorded with every output (the run's options, the rotor)."""
        d = self.options.describe()
        d.update(
            case=self.name,
            drag=self.drag,
            gravity_m_s2=self.gravity,
            unbalance_tangential=self.unbalance_tangential,
            film=self.run.film,
            rotor=self.rotor.description,
            rotor_dof=self.rotor.n,
            n_frb=len(self.frbs),
            ring_rotation=[f.ring.ring_rotation for f in self.frbs],
        )
        return d

    @property
    def n_state(self):
        return 2 * self.rotor.n + 5 * len(self.frbs)

    def layout_of(self, k=0):
        """State indices of (x_s, y_s, x_r, y_r, vx_s, vy_s, vx_r, vy_r, w_r) at FRB k (its journal, its ring)."""
        n = self.rotor.n
        ix, iy = self.rotor.bearings[k]
        xr, yr, vxr, vyr, wr, m = _ring_states(n, len(self.frbs), k)
        return (ix, iy, xr, yr, m + ix, m + iy, vxr, vyr, wr)

    @property
    def layout(self):
        return self.layout_of(0)

    def state_names(self):
        d = self.rotor.dof
        nf = len(self.frbs)
        tag = lambda k: f"{k + 1}" if nf > 1 else ""
        pos = tuple(f"{r}{tag(k)}" for k in range(nf) for r in ("x_r", "y_r"))
        vel = tuple(f"{r}{tag(k)}" for k in range(nf) for r in ("vx_r", "vy_r"))
        return tuple(d) + pos + tuple(f"v.{x}" for x in d) + vel + tuple(f"w_r{tag(k)}" for k in range(nf))


def pack_params(case, film=None):
    """Flat parameter vector of :func:`rhs_packed` for a :class:`RotorCase`."""
    if film is not None:
        case = case.with_options(film=film)
    rot = case.rotor
    frbs = case.frbs  # one per journal (RotorCase checks it)
    n = rot.n
    Mi = np.linalg.inv(rot.M)
    head = np.zeros(N_HEAD)
    head[H_N], head[H_NF], head[H_G] = n, len(frbs), case.gravity
    head[H_UNBT] = 1.0 if case.unbalance_tangential else 0.0
    head[H_DRAG] = 1.0 if case.drag else 0.0
    prof = case.run.speed.packed()
    head[H_NK] = prof.shape[1]
    blocks = []
    cols = []
    offsets = packing.finite_offsets([c.geometry for c in frbs], case.options, case.run.film)
    for (ix, iy), c, off in zip(rot.bearings, frbs, offsets):
        fi, fo = packing.frb_films(
            c.geometry,
            case.options,
            method=case.run.film,  # shared formulation
            n_points=case.run.rectangle_points,
            finite_offsets=off,
        )
        blocks.append(np.concatenate([[ix, iy, c.ring.m_ring, c.ring.spin_inertia], fi, fo]))
        cols += [Mi[:, ix], Mi[:, iy]]
    scale_u = case.unbalance_scale
    mats = [Mi @ rot.K, Mi @ rot.D, Mi @ rot.G]
    vecs = [case.gravity * (Mi @ rot.gravity), scale_u * (Mi @ rot.unbalance_x), scale_u * (Mi @ rot.unbalance_y)]
    return np.concatenate([head] + blocks + [prof.ravel()] + [m.ravel() for m in mats] + vecs + cols)


def n_kinematic(case):
    """The kinematic rows of a rotor case's state (positions whose derivatives are the states
    n_kinematic later): the rotor's n DOF and each ring's x and y."""
    return case.rotor.n + 2 * len(case.frbs)


@njit(cache=True, fastmath=False, inline="always")
def _ring_states(n, nf, k):
    """State indices (x_r, y_r, vx_r, vy_r, w_r) of ring k, and m = n + 2 nf (q' starts there)."""
    m = n + 2 * nf
    return n + 2 * k, n + 2 * k + 1, m + n + 2 * k, m + n + 2 * k + 1, 2 * m + k, m


@njit(cache=True, fastmath=False, inline="always")
def frb_states(p, k):
    """State indices of FRB k: its journal's x and y (ix, iy), its ring's (x_r, y_r, vx_r, vy_r, w_r), and
    m = n + 2 n_frb (the journal's velocities are m + ix, m + iy)."""
    b = frb_block(p, k)
    xr, yr, vxr, vyr, wr, m = _ring_states(int(p[H_N]), int(p[H_NF]), k)
    return int(b[F_IX]), int(b[F_IY]), xr, yr, vxr, vyr, wr, m


def n_margin(p):
    """Monitor margins (1 - eps of each film): two per FRB."""
    return 2 * int(p[H_NF])


@njit(cache=True, fastmath=False, inline="always")
def block_offsets(p):
    """(n, n_frb, profile offset, M^-1 K offset, M^-1 D, M^-1 G, vectors, per-FRB columns)."""
    n = int(p[H_N])
    nf = int(p[H_NF])
    op = N_HEAD + nf * N_FRB_PARAMS
    oK = op + 3 * int(p[H_NK])
    return n, nf, op, oK, oK + n * n, oK + 2 * n * n, oK + 3 * n * n, oK + 3 * n * n + 3 * n


@njit(cache=True, fastmath=False, inline="always")
def frb_block(p, k):
    return p[N_HEAD + k * N_FRB_PARAMS : N_HEAD + (k + 1) * N_FRB_PARAMS]


@njit(cache=True, fastmath=False)
def profile_view(p):
    n, nf, op, oK, oD, oG, ov, oc = block_offsets(p)
    nk = int(p[H_NK])
    return p[op : op + 3 * nk].reshape((3, nk))


@njit(cache=True, fastmath=False, inline="always")
def rotor_rows(t, y, p, dydt):
    """The rotor's rows of dy/dt (kinematic and M^-1 (unbalance + gravity - K q - (D + w_s G) q'));
    returns the shaft speed (rad/s)."""
    n, nf, op, oK, oD, oG, ov, oc = block_offsets(p)
    ws, dws, beta = shaft_speed(profile_view(p), t)
    cb = math.cos(beta)
    sb = math.sin(beta)
    cx = ws * ws * cb + p[H_UNBT] * dws * sb
    cy = ws * ws * sb - p[H_UNBT] * dws * cb
    m = n + 2 * nf
    for i in range(n):
        dydt[i] = y[m + i]
        s = p[ov + i] + cx * p[ov + n + i] + cy * p[ov + 2 * n + i]
        rk = oK + i * n
        rd = oD + i * n
        rg = oG + i * n
        for j in range(n):
            s -= p[rk + j] * y[j] + (p[rd + j] + ws * p[rg + j]) * y[m + j]
        dydt[m + i] = s
    return ws


@njit(cache=True, fastmath=False, inline="always")
def frb_rows(k, y, p, tmeta, tdata, fi, fo, ws, ld, oi, oo, dydt, method):
    """FRB k's loads (its films' parameters fi, fo; their METHOD_* code ``method``:
    :func:`frbfast.models.frb.frb_loads`) into the rotor's rows and its ring's rows of dy/dt; the loads stay in ld, the films'
    outputs in oi, oo."""
    n, nf, op, oK, oD, oG, ov, oc = block_offsets(p)
    b = frb_block(p, k)
    ix, iy, xr, yr, vxr, vyr, wr, m = frb_states(p, k)
    st = frb.BearingState(y[ix], y[iy], y[m + ix], y[m + iy], ws, y[xr], y[yr], y[vxr], y[vyr], y[wr])
    frb.frb_loads(fi, fo, tmeta, tdata, p[H_DRAG] != 0.0, st, ld, oi, oo, bool(False), method)
    fx = ld[frb.L_FXS]
    fy = ld[frb.L_FYS]
    cxo = oc + 2 * k * n
    for i in range(n):
        dydt[m + i] += fx * p[cxo + i] + fy * p[cxo + n + i]
    mr = b[F_MR]
    dydt[xr] = y[vxr]
    dydt[yr] = y[vyr]
    dydt[vxr] = ld[frb.L_FXR] / mr + p[H_G]
    dydt[vyr] = ld[frb.L_FYR] / mr
    dydt[wr] = ld[frb.L_TR] / b[F_IR]


@njit(cache=True, fastmath=False)
def _accel(t, y, p, tmeta, tdata, work, dydt, method):
    """dy/dt of the rotor + FRBs; returns the shaft speed (rad/s)."""
    oi = work[0 : dispatch.N_OUT]
    oo = work[dispatch.N_OUT : 2 * dispatch.N_OUT]
    ld = work[2 * dispatch.N_OUT : 2 * dispatch.N_OUT + frb.N_LOADS]
    ws = rotor_rows(t, y, p, dydt)
    for k in range(int(p[H_NF])):
        b = frb_block(p, k)
        frb_rows(k, y, p, tmeta, tdata, b[F_FI:F_FO], b[F_FO:N_FRB_PARAMS], ws, ld, oi, oo, dydt, method)
    return ws


@njit(cache=True, fastmath=False, inline="always")
def jac_rotor_rows(t, y, p, J):
    """J zeroed, then the rotor's exact rows (-M^-1 K, -M^-1 (D + w_s G), kinematic); returns w_s."""
    n, nf, op, oK, oD, oG, ov, oc = block_offsets(p)
    ws = shaft_speed(profile_view(p), t)[0]
    N = y.size
    for i in range(N):
        for j in range(N):
            J[i, j] = 0.0
    m = n + 2 * nf
    for i in range(n):
        J[i, m + i] = 1.0
        for j in range(n):
            J[m + i, j] = -p[oK + i * n + j]
            J[m + i, m + j] = -(p[oD + i * n + j] + ws * p[oG + i * n + j])
    return ws


@njit(cache=True, fastmath=False, inline="always")
def jac_frb_rows(k, y, p, tmeta, tdata, fi, fo, ws, steps, st, dL, ld, idx, J, method):
    """FRB k's rows and columns of J (its films' parameters fi, fo) from
    :func:`frbfast.models.frb.frb_load_jacobian` (film-by-film differences)."""
    n, nf, op, oK, oD, oG, ov, oc = block_offsets(p)
    b = frb_block(p, k)
    ix, iy, xr, yr, vxr, vyr, wr, m = frb_states(p, k)
    J[xr, vxr] = 1.0
    J[yr, vyr] = 1.0
    # FRB inputs (xs, ys, vxs, vys, xr, yr, vxr, vyr, wr) -> state indices
    idx[0], idx[1], idx[2], idx[3] = ix, iy, m + ix, m + iy
    idx[4], idx[5], idx[6], idx[7], idx[8] = xr, yr, vxr, vyr, wr
    for q in range(frb.N_INPUTS):
        st[q] = steps[idx[q]]
    bs = frb.BearingState(y[ix], y[iy], y[m + ix], y[m + iy], ws, y[xr], y[yr], y[vxr], y[vyr], y[wr])
    frb.frb_load_jacobian(fi, fo, tmeta, tdata, p[H_DRAG] != 0.0, bs, st, dL, ld, bool(False), method)
    cxo = oc + 2 * k * n
    for q in range(frb.N_INPUTS):
        c = idx[q]
        for i in range(n):
            J[m + i, c] += dL[frb.L_FXS, q] * p[cxo + i] + dL[frb.L_FYS, q] * p[cxo + n + i]
        J[vxr, c] += dL[frb.L_FXR, q] / b[F_MR]
        J[vyr, c] += dL[frb.L_FYR, q] / b[F_MR]
        J[wr, c] += dL[frb.L_TR, q] / b[F_IR]


@njit(cache=True, fastmath=False)
def monitor_packed(t, y, p, tab, work, out):
    """Margins 1 - eps of both films of every FRB (out[:2 n_frb]); then, if out has room, the
    squeeze-wedge velocity directions of every film (literal-thesis shear jumps)."""
    nf = int(p[H_NF])
    ws = shaft_speed(profile_view(p), t)[0]
    for k in range(nf):
        b = frb_block(p, k)
        ix, iy, xr, yr, vxr, vyr, wr, m = frb_states(p, k)
        fi = b[F_FI:F_FO]
        fo = b[F_FO:N_FRB_PARAMS]
        out[2 * k] = 1.0 - math.hypot(y[ix] - y[xr], y[iy] - y[yr]) / fi[dispatch.P_C]
        out[2 * k + 1] = 1.0 - math.hypot(y[xr], y[yr]) / fo[dispatch.P_C]
        if out.size >= 2 * nf + 4 * nf:
            o = 2 * nf + 4 * k
            wb = dispatch.wedge_speed(ws, y[wr], int(fi[dispatch.P_WEDGE]))
            out[o] = (y[m + ix] - y[vxr]) + (y[iy] - y[yr]) * wb
            out[o + 1] = (y[m + iy] - y[vyr]) - (y[ix] - y[xr]) * wb
            wb = dispatch.wedge_speed(y[wr], 0.0, int(fo[dispatch.P_WEDGE]))
            out[o + 2] = y[vxr] + y[yr] * wb
            out[o + 3] = y[vyr] - y[xr] * wb


@functools.cache
def compiled(method):
    """The integrator-facing functions (rhs, jac, film_outputs_along) of the films' METHOD_* code
    ``method`` (:mod:`frbfast.models.contract`), each method's own, compiled when a run first needs it."""

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def rhs_packed(t, y, p, tab, work, dydt):
        """dy/dt in the integrator's signature (see frbfast.integrate.common)."""
        _accel(t, y, p, tab[:tk_n_meta], tab[tk_n_meta:], work, dydt, method)

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def jac_packed(t, y, f0, steps, p, tab, work, J):
        """Exact rotor rows (-M^-1 K, -M^-1 (D + w_s G)), FRB rows and columns from
        :func:`frbfast.models.frb.frb_load_jacobian` (film-by-film differences)."""
        tmeta = tab[:tk_n_meta]
        tdata = tab[tk_n_meta:]
        ws = jac_rotor_rows(t, y, p, J)
        st = np.empty(frb.N_INPUTS)
        dL = np.empty((frb.N_LOADS, frb.N_INPUTS))
        ld_unused = np.empty(frb.N_LOADS)
        idx = np.empty(frb.N_INPUTS, dtype=np.int64)
        for k in range(int(p[H_NF])):
            b = frb_block(p, k)
            jac_frb_rows(k, y, p, tmeta, tdata, b[F_FI:F_FO], b[F_FO:N_FRB_PARAMS], ws, steps, st, dL, ld_unused, idx, J, method)

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def film_outputs_along(t, y, p, tab, k=0):
        """Film outputs of FRB k along a trajectory: (n, 2, N_OUT) inner and outer film, and w_s (n)."""
        prof = profile_view(p)
        b = frb_block(p, k)
        ix, iy, xr, yr, vxr, vyr, wr, m = frb_states(p, k)
        ws = shaft_speeds(prof, t)
        idx = np.array([ix, iy, m + ix, m + iy, xr, yr, vxr, vyr, wr])
        return frb.outputs_along(
            b[F_FI:F_FO], b[F_FO:N_FRB_PARAMS], tab[:tk_n_meta], tab[tk_n_meta:], p[H_DRAG] != 0.0, ws, y, idx, method
        ), ws

    return rhs_packed, jac_packed, film_outputs_along


def speed_profile(p):
    """The packed speed profile (3, n_knots) of a parameter vector (Python side)."""
    return profile_view(p)


def build(case):
    """The :class:`frbfast.models.contract.Model` of a rotor case (isothermal films)."""
    n_kin = n_kinematic(case)
    rhs_packed, jac_packed, film_outputs_along = compiled(contract.method_code(case))
    return contract.Model(
        name="rotor_frb",
        case=case,
        state_names=tuple(case.state_names()),
        layout=tuple(case.layout),
        rhs=rhs_packed,
        jac=jac_packed,
        monitor=monitor_packed,
        film_outputs_along=film_outputs_along,
        n_work=N_WORK,
        state_atol=np.full(len(case.state_names()), case.run.atol),
        jac_writes_rhs=False,
        kinematic_full=n_kin,
        kinematic_simplified=n_kin,
        slow_states=0,
        n_frbs=len(case.frbs),
        thermal=False,
        pack_params=lambda film=None: pack_params(case, film),
        n_margin=n_margin,
        speed_profile=speed_profile,
    )
