"""A finite-element (or any matrix) rotor on one floating ring bearing, compiled.

The rotor (:class:`frbfast.models.beam.Rotor`, full or Craig-Bampton reduced) is linear; the
FRB (:mod:`frbfast.models.frb`) acts on its journal DOF (ix, iy) and on the ring:

    M q'' + (D + w_s G) q' + K q = g f_g + U(t) + B F_s(q_b, q_b', ring)
    m_r a_r = F_r + m_r g e_x,    I_r w_r' = T_r

with f_g the rotor's gravity load vector, U the unbalance loads (u w_s^2 (cos b, sin b) -
k u w_s' (-sin b, cos b) on each DOF's share u of the unbalance, thesis [2.4]) and B the
journal's x and y columns. State: y = (q (n), q' (n), x_r, y_r, vx_r, vy_r, w_r).

The integrator sees the same three functions as for the point-mass model (``rhs_packed``,
``jac_packed``, ``monitor_packed``); M^-1 is applied once when packing, so a right-hand side
costs four n x n products plus the two films.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numba import njit

from .. import params as P
from ..film import kernel as fk
from ..film.table_kernel import N_META as tk_n_meta
from ..integrate.common import JAC_SIG, MONITOR_SIG, RHS_SIG
from . import beam, frb
from .point_mass import pack_tables, shaft_speed  # noqa: F401  (pack_tables: same table packing)

# p header: n, ix, iy, m_r, I_r, g, unbalance tangential term (0/1), drag (0/1), films, n_knots
H_N, H_IX, H_IY, H_MR, H_IR, H_G, H_UNBT, H_DRAG = range(8)
H_FI = 8
H_FO = H_FI + fk.N_FILM_PARAMS
H_NK = H_FO + fk.N_FILM_PARAMS
H_PROF = H_NK + 1
N_MARGIN = 2
N_WORK = 2 * fk.N_OUT + frb.N_LOADS


@dataclass(frozen=True)
class RotorCase:
    """A rotor case: the assembled rotor and the FRB/ring/speed/options of ``frb`` (a
    :class:`frbfast.params.PointMassCase` whose shaft mass is unused). Attributes not defined
    here (options, rtol, atol, output_dt, duration, film_method, geometry, ...) are the FRB case's."""

    name: str
    rotor: beam.Rotor
    frb: P.PointMassCase
    notes: tuple = ()
    unbalance_scale: float = 1.0      # multiplies the rotor's unbalance vectors (kg m per unit)

    def __getattr__(self, item):
        if item.startswith("__"):
            raise AttributeError(item)
        return getattr(self.frb, item)

    def with_options(self, **changes):
        return replace(self, frb=self.frb.with_options(**changes))

    def describe(self):
        d = dict(self.frb.describe())
        d["rotor"] = self.rotor.description
        d["rotor_dof"] = self.rotor.n
        return d

    @property
    def n_state(self):
        return 2 * self.rotor.n + 5

    @property
    def layout(self):
        """State indices of (x_s, y_s, x_r, y_r, vx_s, vy_s, vx_r, vy_r, w_r): the journal at the FRB."""
        n = self.rotor.n
        ix, iy = self.rotor.bearings[0]
        return (ix, iy, 2 * n, 2 * n + 1, n + ix, n + iy, 2 * n + 2, 2 * n + 3, 2 * n + 4)

    def state_names(self):
        d = self.rotor.dof
        return tuple(d) + tuple(f"v.{x}" for x in d) + ("x_r", "y_r", "vx_r", "vy_r", "w_r")


def pack_params(case, film=None):
    """Flat parameter vector of :func:`rhs_packed` for a :class:`RotorCase`."""
    if film is not None:
        case = case.with_options(film_method=film)
    rot = case.rotor
    if len(rot.bearings) != 1:
        raise P.ParameterError(f"rotor {rot.description!r}: {len(rot.bearings)} FRBs; the run-up model takes one")
    n = rot.n
    ix, iy = rot.bearings[0]
    Mi = np.linalg.inv(rot.M)
    fi, fo = case.geometry.films(case.options, method=case.film_method)
    prof = case.speed.packed()
    head = np.zeros(H_FI)
    head[H_N], head[H_IX], head[H_IY] = n, ix, iy
    head[H_MR], head[H_IR], head[H_G] = case.ring.m_ring, case.ring.I_ring, case.gravity
    head[H_UNBT] = 1.0 if case.shaft.unbalance_tangential else 0.0
    head[H_DRAG] = 1.0 if case.drag else 0.0
    scale_u = case.unbalance_scale
    blocks = [Mi @ rot.K, Mi @ rot.D, Mi @ rot.G]
    vecs = [case.gravity * (Mi @ rot.gravity), scale_u * (Mi @ rot.unbalance_x), scale_u * (Mi @ rot.unbalance_y),
            Mi[:, ix], Mi[:, iy]]
    return np.concatenate([head, fi, fo, [prof.shape[1]], prof.ravel()] + [b.ravel() for b in blocks] + vecs)


@njit(cache=True, inline="always")
def _offsets(p):
    n = int(p[H_N])
    nk = int(p[H_NK])
    o = H_PROF + 3 * nk
    return n, nk, o, o + n * n, o + 2 * n * n, o + 3 * n * n


@njit(cache=True)
def _accel(t, y, p, tmeta, tdata, work, dydt):
    """dy/dt of the rotor + FRB; returns the shaft speed (rad/s)."""
    n, nk, oK, oD, oG, ov = _offsets(p)
    prof = p[H_PROF:H_PROF + 3 * nk].reshape((3, nk))
    ws, dws, beta = shaft_speed(prof, t)
    ix = int(p[H_IX])
    iy = int(p[H_IY])
    fi = p[H_FI:H_FO]
    fo = p[H_FO:H_NK]
    oi = work[0:fk.N_OUT]
    oo = work[fk.N_OUT:2 * fk.N_OUT]
    ld = work[2 * fk.N_OUT:2 * fk.N_OUT + frb.N_LOADS]
    r0 = 2 * n
    frb.frb_loads(fi, fo, tmeta, tdata, p[H_DRAG] != 0.0, y[ix], y[iy], y[n + ix], y[n + iy], ws,
                  y[r0], y[r0 + 1], y[r0 + 2], y[r0 + 3], y[r0 + 4], ld, oi, oo)
    cb = math.cos(beta)
    sb = math.sin(beta)
    cx = ws * ws * cb + p[H_UNBT] * dws * sb
    cy = ws * ws * sb - p[H_UNBT] * dws * cb
    fx = ld[frb.L_FXS]
    fy = ld[frb.L_FYS]
    for i in range(n):
        dydt[i] = y[n + i]
        s = p[ov + i] + cx * p[ov + n + i] + cy * p[ov + 2 * n + i] + fx * p[ov + 3 * n + i] + fy * p[ov + 4 * n + i]
        rk = oK + i * n
        rd = oD + i * n
        rg = oG + i * n
        for j in range(n):
            s -= p[rk + j] * y[j] + (p[rd + j] + ws * p[rg + j]) * y[n + j]
        dydt[n + i] = s
    mr = p[H_MR]
    dydt[r0] = y[r0 + 2]
    dydt[r0 + 1] = y[r0 + 3]
    dydt[r0 + 2] = ld[frb.L_FXR] / mr + p[H_G]
    dydt[r0 + 3] = ld[frb.L_FYR] / mr
    dydt[r0 + 4] = ld[frb.L_TR] / p[H_IR]
    return ws


@njit(RHS_SIG, cache=True)
def rhs_packed(t, y, p, tab, work, dydt):
    """dy/dt in the integrator's signature (see frbfast.integrate.common)."""
    _accel(t, y, p, tab[:tk_n_meta], tab[tk_n_meta:], work, dydt)


@njit(JAC_SIG, cache=True)
def jac_packed(t, y, f0, steps, p, tab, work, J):
    """Exact rotor rows (-M^-1 K, -M^-1 (D + w_s G)), FRB rows and columns from
    :func:`frbfast.models.frb.frb_load_jacobian` (film-by-film differences)."""
    tmeta = tab[:tk_n_meta]
    tdata = tab[tk_n_meta:]
    n, nk, oK, oD, oG, ov = _offsets(p)
    prof = p[H_PROF:H_PROF + 3 * nk].reshape((3, nk))
    ws = shaft_speed(prof, t)[0]
    ix = int(p[H_IX])
    iy = int(p[H_IY])
    r0 = 2 * n
    N = 2 * n + 5
    for i in range(N):
        for j in range(N):
            J[i, j] = 0.0
    for i in range(n):
        J[i, n + i] = 1.0
        for j in range(n):
            J[n + i, j] = -p[oK + i * n + j]
            J[n + i, n + j] = -(p[oD + i * n + j] + ws * p[oG + i * n + j])
    J[r0, r0 + 2] = 1.0
    J[r0 + 1, r0 + 3] = 1.0
    # FRB inputs (xs, ys, vxs, vys, xr, yr, vxr, vyr, wr) -> state indices
    idx = np.array([ix, iy, n + ix, n + iy, r0, r0 + 1, r0 + 2, r0 + 3, r0 + 4])
    st = np.empty(frb.N_INPUTS)
    for k in range(frb.N_INPUTS):
        st[k] = steps[idx[k]]
    dL = np.empty((frb.N_LOADS, frb.N_INPUTS))
    frb.frb_load_jacobian(p[H_FI:H_FO], p[H_FO:H_NK], tmeta, tdata, p[H_DRAG] != 0.0, y[ix], y[iy], y[n + ix],
                          y[n + iy], ws, y[r0], y[r0 + 1], y[r0 + 2], y[r0 + 3], y[r0 + 4], st, dL)
    for k in range(frb.N_INPUTS):
        c = idx[k]
        for i in range(n):
            J[n + i, c] += dL[frb.L_FXS, k] * p[ov + 3 * n + i] + dL[frb.L_FYS, k] * p[ov + 4 * n + i]
        J[r0 + 2, c] += dL[frb.L_FXR, k] / p[H_MR]
        J[r0 + 3, c] += dL[frb.L_FYR, k] / p[H_MR]
        J[r0 + 4, c] += dL[frb.L_TR, k] / p[H_IR]


@njit(MONITOR_SIG, cache=True)
def monitor_packed(t, y, p, tab, work, out):
    """Margins 1 - eps of both films; then the squeeze-wedge velocity directions (literal mode)."""
    n = int(p[H_N])
    ix = int(p[H_IX])
    iy = int(p[H_IY])
    r0 = 2 * n
    fi = p[H_FI:H_FO]
    fo = p[H_FO:H_NK]
    out[0] = 1.0 - math.hypot(y[ix] - y[r0], y[iy] - y[r0 + 1]) / fi[fk.P_C]
    out[1] = 1.0 - math.hypot(y[r0], y[r0 + 1]) / fo[fk.P_C]
    if out.size >= N_MARGIN + 4:
        nk = int(p[H_NK])
        prof = p[H_PROF:H_PROF + 3 * nk].reshape((3, nk))
        ws = shaft_speed(prof, t)[0]
        wb = fk.wedge_speed(ws, y[r0 + 4], int(fi[fk.P_WEDGE]))
        out[2] = (y[n + ix] - y[r0 + 2]) + (y[iy] - y[r0 + 1]) * wb
        out[3] = (y[n + iy] - y[r0 + 3]) - (y[ix] - y[r0]) * wb
        wb = fk.wedge_speed(y[r0 + 4], 0.0, int(fo[fk.P_WEDGE]))
        out[4] = y[r0 + 2] + y[r0 + 1] * wb
        out[5] = y[r0 + 3] - y[r0] * wb


@njit(cache=True)
def derived_batch(t, y, p, tab):
    """Film outputs along a trajectory: (n, 2, N_OUT) inner and outer film, and w_s (n)."""
    tmeta = tab[:tk_n_meta]
    tdata = tab[tk_n_meta:]
    n = int(p[H_N])
    nk = int(p[H_NK])
    prof = p[H_PROF:H_PROF + 3 * nk].reshape((3, nk))
    ix = int(p[H_IX])
    iy = int(p[H_IY])
    r0 = 2 * n
    m = t.size
    res = np.empty((m, 2, fk.N_OUT))
    ws = np.empty(m)
    ld = np.empty(frb.N_LOADS)
    for k in range(m):
        w = shaft_speed(prof, t[k])[0]
        ws[k] = w
        yk = y[k]
        frb.frb_loads(p[H_FI:H_FO], p[H_FO:H_NK], tmeta, tdata, p[H_DRAG] != 0.0, yk[ix], yk[iy], yk[n + ix],
                      yk[n + iy], w, yk[r0], yk[r0 + 1], yk[r0 + 2], yk[r0 + 3], yk[r0 + 4], ld, res[k, 0], res[k, 1])
    return res, ws


def speed_profile(p):
    """The packed speed profile (3, n_knots) of a parameter vector (Python side)."""
    nk = int(p[H_NK])
    return p[H_PROF:H_PROF + 3 * nk].reshape((3, nk))


# ------------------------------------------------------------------------------ the demonstrator

# Thesis table 4.5 has 10 nodes / 9 elements in four colours (element lengths 15.4, 3.0, 5.0 and
# 17.5 mm); with the segment lengths of table 4.4 kept exact, the split used here is
#   4 x 15.425 mm (r 4 mm) | 1 x 6.0 mm (r 6 mm; the table's two 3 mm elements as one) |
#   17.5, 5.0, 5.0, 17.5 mm (r 3 mm)
# with the hinge at node 0 and the FRB on node 7, the middle of the 3 mm journal (assumed).
DEMONSTRATOR_SPLIT = ((4, None), (1, None), (None, (17.5e-3, 5e-3, 5e-3, 17.5e-3)))
DEMONSTRATOR_BEARING_NODE = 7


def from_spec(spec, n_modes=None, timoshenko=None, bearing_node=None):
    """A :class:`RotorCase` from a :class:`frbfast.cases.BeamCaseSpec` (the demonstrator layout
    above; ``n_modes`` Craig-Bampton modes, 0 for the full model; defaults from the spec)."""
    n_modes = spec.n_modes if n_modes is None else n_modes
    timoshenko = spec.timoshenko if timoshenko is None else timoshenko
    node = spec.bearing_node if bearing_node is None else bearing_node
    secs = []
    lengths = []
    for k, seg in enumerate(spec.segments):
        length, radius = float(seg[0]), float(seg[1])
        split = DEMONSTRATOR_SPLIT[k] if k < len(DEMONSTRATOR_SPLIT) and len(spec.segments) == 3 else (1, None)
        if split[1] is not None:
            if abs(sum(split[1]) - length) > 1e-9:
                raise P.ParameterError(f"segment {k}: length {length:g} m does not match the element split")
            for el in split[1]:
                secs.append(beam.Section(el, radius, density=spec.density, youngs_modulus=spec.youngs_modulus))
                lengths.append(el)
        else:
            secs.append(beam.Section(length, radius, density=spec.density, youngs_modulus=spec.youngs_modulus,
                                     n_elements=split[0]))
    n_el = sum(s.n_elements for s in secs)
    node = DEMONSTRATOR_BEARING_NODE if node is None else int(node)
    rot = beam.assemble(secs, supports=[beam.Support(0, "hinge")], bearing_nodes=[node], shear=bool(timoshenko),
                        unbalance_kgm=1.0, description=f"demonstrator shaft, {n_el} elements, FRB at node {node}")
    if n_modes:
        rot = rot.reduce(n_modes)
    notes = tuple(spec.assumptions) + (
        "elements: 4 x 15.425 mm (r 4 mm), 1 x 6 mm (r 6 mm), 17.5 + 5 + 5 + 17.5 mm (r 3 mm); "
        f"hinge at node 0, FRB at node {node}; unbalance distributed over the shaft by mass",)
    return RotorCase(name=spec.name, rotor=rot, frb=spec.bearing, notes=notes,
                     unbalance_scale=spec.bearing.shaft.unbalance_kgm)


# ------------------------------------------------------------------------------ linear analysis

def bearing_static_load(rotor, gravity=9.81):
    """Static load (N, along +x) the FRB journal carries: the reaction with the journal held fixed
    (exact for a statically determinate rotor, e.g. a hinge and one bearing)."""
    ix, iy = rotor.bearings[0]
    b = [ix, iy]
    f = [i for i in range(rotor.n) if i not in b]
    F = gravity * rotor.gravity
    qf = np.linalg.solve(rotor.K[np.ix_(f, f)], F[f])
    R = F[b] - rotor.K[np.ix_(b, f)] @ qf
    return float(R[0])


def linearised(case, rpm, tables=None):
    """The rotor with its FRB linearised at the steady operating point at ``rpm``: a
    :class:`frbfast.models.beam.Rotor` over the rotor DOF plus the ring's x and y, and the
    :class:`frbfast.equilibrium.Equilibrium` it was linearised at.

    The operating point is that of the point-mass FRB carrying the journal's static load
    (:func:`bearing_static_load`); the film forces are linearised in the journal's and the
    ring's displacements and velocities (film-by-film differences), with the ring speed held at
    its steady value (the ring's spin dynamics is left out of the linear model).
    """
    from dataclasses import replace as dc_replace

    from .. import equilibrium
    from ..film import table_kernel as tk
    rot = case.rotor
    load = bearing_static_load(rot, case.gravity)
    if not load > 0:
        raise P.ParameterError(f"rotor {rot.description!r}: the FRB journal carries {load:g} N; the linear "
                               "analysis needs a positive static load along +x (gravity)")
    pm_case = dc_replace(case.frb, shaft=dc_replace(case.frb.shaft, m_shaft=load / case.gravity))
    if tables is None and case.film_method == "table":
        from ..film import tables as film_tables
        t = film_tables.load()
        tables = (t.meta, t.data)
    tmeta, tdata = tables if tables is not None else (fk.NO_TABLE, fk.NO_TABLE)
    eq = equilibrium.solve(pm_case, rpm, tables=tables)
    y = eq.state()
    ws = rpm * P.RPM
    fi, fo = case.geometry.films(case.options, method=case.film_method)
    steps = np.empty(frb.N_INPUTS)
    C = case.geometry.C_inner
    steps[:] = 1e-7 * C
    steps[[frb.I_VXS, frb.I_VYS, frb.I_VXR, frb.I_VYR]] = 1e-7 * C * max(ws, 1.0)
    steps[frb.I_WR] = 1e-7 * max(abs(y[8]), 1.0)
    dL = np.empty((frb.N_LOADS, frb.N_INPUTS))
    frb.frb_load_jacobian(fi, fo, tmeta, tdata, case.drag, y[0], y[1], 0.0, 0.0, ws, y[2], y[3], 0.0, 0.0, y[8],
                          steps, dL)
    n = rot.n
    ix, iy = rot.bearings[0]
    rows = {frb.L_FXS: ix, frb.L_FYS: iy, frb.L_FXR: n, frb.L_FYR: n + 1}
    cols_q = {frb.I_XS: ix, frb.I_YS: iy, frb.I_XR: n, frb.I_YR: n + 1}
    cols_v = {frb.I_VXS: ix, frb.I_VYS: iy, frb.I_VXR: n, frb.I_VYR: n + 1}
    pad = lambda A: np.pad(A, ((0, 2), (0, 2)))
    K, D, M, G = pad(rot.K), pad(rot.D), pad(rot.M), pad(rot.G)
    M[n, n] = M[n + 1, n + 1] = case.ring.m_ring
    for r, i in rows.items():
        for c, j in cols_q.items():
            K[i, j] -= dL[r, c]
        for c, j in cols_v.items():
            D[i, j] -= dL[r, c]
    lin = beam.Rotor(M=M, D=D, K=K, G=G, dof=list(rot.dof) + ["ring.x", "ring.y"], bearings=rot.bearings,
                     gravity=np.pad(rot.gravity, (0, 2)), unbalance_x=np.pad(rot.unbalance_x, (0, 2)),
                     unbalance_y=np.pad(rot.unbalance_y, (0, 2)), z=rot.z,
                     description=f"{rot.description}, FRB linearised at {rpm:g} RPM")
    return lin, eq


def campbell(case, rpms, n_modes=6, tables=None):
    """Campbell diagram of the rotor on its linearised FRB: for each speed (RPM) the damped
    natural frequencies (Hz), damping ratios and whirl directions of the lowest ``n_modes``.
    Returns a dict of arrays: rpm (m,), freq_hz (m, n_modes), zeta (m, n_modes), direction
    (m lists)."""
    F, Z, W = [], [], []
    for rpm in rpms:
        lin, _ = linearised(case, rpm, tables)
        f, z, d, _ = lin.modes(rpm * P.RPM, n_modes=n_modes)
        F.append(np.pad(f, (0, n_modes - len(f)), constant_values=np.nan))
        Z.append(np.pad(z, (0, n_modes - len(z)), constant_values=np.nan))
        W.append(list(d) + [""] * (n_modes - len(d)))
    return {"rpm": np.asarray(rpms, float), "freq_hz": np.array(F), "zeta": np.array(Z), "direction": W}
