"""Linear analysis of a rotor on its FRBs: the FRBs linearised at their steady operating point,
and the Campbell diagram (natural frequencies, damping and whirl direction against speed).

It sits above the models and the steady operating point (:mod:`frbfast.equilibrium`), which it
uses: the operating point of FRB k is that of the point-mass FRB carrying journal k's static
load, and the film forces are differenced about it.
"""

from __future__ import annotations

import numpy as np

from . import equilibrium
from . import params
from .film import dispatch
from .film import packing
from .models import beam, frb
from .models import point_mass as pm


def bearing_static_loads(rotor, gravity=9.81):
    """Static loads (N, along +x) the FRB journals carry: the reactions with the journals held
    fixed (exact for a statically determinate rotor, e.g. a hinge and one bearing)."""
    b = [i for pair in rotor.bearings for i in pair]
    f = [i for i in range(rotor.n) if i not in b]
    F = gravity * rotor.gravity
    qf = np.linalg.solve(rotor.K[np.ix_(f, f)], F[f]) if f else np.zeros(0)
    R = F[b] - rotor.K[np.ix_(b, f)] @ qf
    return R[0::2].copy()


def bearing_static_load(rotor, gravity=9.81, k=0):
    """Static load (N, along +x) of journal k (see :func:`bearing_static_loads`)."""
    return float(bearing_static_loads(rotor, gravity)[k])


def linearised(case, rpm, tables=None):
    """The rotor with its FRBs linearised at the steady operating point at ``rpm``: a
    :class:`frbfast.models.beam.Rotor` over the rotor DOF plus each ring's x and y, and the
    :class:`frbfast.equilibrium.Equilibrium` of each FRB (a tuple).

    The operating point of FRB k is that of the point-mass FRB carrying journal k's static load
    (:func:`bearing_static_loads`); the film forces are linearised in the journal's and the
    ring's displacements and velocities (film-by-film differences), with the ring speed held at
    its steady value (the ring's spin dynamics is left out of the linear model). At 0 RPM: the
    centred films at rest (:func:`frb_jacobian`), the Equilibrium None.
    """
    rot = case.rotor
    n = rot.n
    nf = len(case.frbs)
    pad = lambda A: np.pad(A, ((0, 2 * nf), (0, 2 * nf)))
    K, D, M, G = pad(rot.K), pad(rot.D), pad(rot.M), pad(rot.G)
    eqs = []
    for k, (c, (ix, iy)) in enumerate(zip(case.frbs, rot.bearings)):
        eq, dL = frb_jacobian(case, rpm, k, tables)
        eqs.append(eq)
        jr = n + 2 * k
        M[jr, jr] = M[jr + 1, jr + 1] = c.ring.m_ring
        rows = {frb.L_FXS: ix, frb.L_FYS: iy, frb.L_FXR: jr, frb.L_FYR: jr + 1}
        cols_q = {frb.I_XS: ix, frb.I_YS: iy, frb.I_XR: jr, frb.I_YR: jr + 1}
        cols_v = {frb.I_VXS: ix, frb.I_VYS: iy, frb.I_VXR: jr, frb.I_VYR: jr + 1}
        for r, i in rows.items():
            for cq, j in cols_q.items():
                K[i, j] -= dL[r, cq]
            for cv, j in cols_v.items():
                D[i, j] -= dL[r, cv]
    rings = [f"ring{k + 1 if nf > 1 else ''}.{a}" for k in range(nf) for a in ("x", "y")]
    z2 = np.zeros(2 * nf)
    lin = beam.Rotor(
        M=M,
        D=D,
        K=K,
        G=G,
        dof=list(rot.dof) + rings,
        bearings=rot.bearings,
        gravity=np.concatenate([rot.gravity, z2]),
        unbalance_x=np.concatenate([rot.unbalance_x, z2]),
        unbalance_y=np.concatenate([rot.unbalance_y, z2]),
        z=rot.z,
        description=f"{rot.description}, FRBs linearised at {rpm:g} RPM",
    )
    return lin, tuple(eqs)


def point_mass_case(case, k=0):
    """FRB k of a rotor case as a :class:`frbfast.params.PointMassCase`: the point mass carrying journal
    k's static load (:func:`bearing_static_loads`, m_shaft = load / g) on that FRB, with the rotor's run,
    film formulation, drag and gravity and no unbalance (a steady state has none). The FRB's steady
    operating point is this case's (:func:`frbfast.equilibrium.solve`, :func:`frbfast.thermal.steady_state`)."""
    rot = case.rotor
    load = bearing_static_loads(rot, case.gravity)[k]
    if not load > 0:
        raise params.ParameterError(
            f"rotor {rot.description!r}: FRB {k + 1} carries {load:g} N; the linear "
            "analysis needs a positive static load along +x (gravity)"
        )
    return params.PointMassCase(
        name=f"{case.name}: FRB {k + 1}",
        frb=case.frbs[k],
        shaft=params.PointMassShaft(load / case.gravity, 0.0, case.unbalance_tangential),
        run=case.run,
        options=case.options,
        drag=case.drag,
        gravity=case.gravity,
    )


def frb_jacobian(case, rpm, k=0, tables=None):
    """(Equilibrium, dL) of FRB k of a rotor case at ``rpm``: its steady operating point (the
    point-mass FRB carrying journal k's static load, :func:`bearing_static_loads`) and the
    derivatives of its loads (:data:`frbfast.models.frb.L_FXS` ...) in its inputs
    (:data:`frbfast.models.frb.I_XS` ...), film-by-film differences.

    At 0 RPM the films carry no load and there is no operating point (Equilibrium None): they
    are linearised about the centred position at rest, where they act as squeeze-film dampers
    only (no stiffness; for a short full film c = pi mu R L^3 / C^3 on each axis). An FRB with thermal
    films is linearised at its steady thermal state (:func:`frbfast.thermal.steady_state`: the films'
    viscosities and clearances at their temperatures; the Equilibrium is that state's ``mechanics``)."""
    rpm = params.check_real("rpm", rpm, unit="RPM", lo=0.0, lo_open=False)
    pm_case = point_mass_case(case, k)
    c = pm_case.frb
    tables = equilibrium.tables_of(pm_case, tables)
    tmeta, tdata = tables if tables is not None else (dispatch.NO_TABLE, dispatch.NO_TABLE)
    geo = c.geometry
    if rpm > 0 and c.thermal is not None:  # thermal films: at their steady temperatures (frbfast.thermal)
        from . import thermal

        ss = thermal.steady_state(pm_case, rpm, tables=tables)
        eq = ss.mechanics
        geo = thermal.case_at(
            pm_case, c.thermal, ss.temperature_inner_c, ss.temperature_outer_c, ss.temperature_ring_c
        ).frb.geometry
    else:
        eq = equilibrium.solve(pm_case, rpm, tables=tables) if rpm > 0 else None
    y = eq.state() if eq is not None else np.zeros(9)
    ws = rpm * params.RPM
    offsets = packing.finite_offsets([geo], case.options, case.run.film)[0]
    fi, fo = packing.frb_films(
        geo, case.options, method=case.run.film, n_points=case.run.rectangle_points, finite_offsets=offsets
    )
    steps = np.empty(frb.N_INPUTS)
    C = c.geometry.C_inner
    steps[:] = 1e-7 * C
    steps[[frb.I_VXS, frb.I_VYS, frb.I_VXR, frb.I_VYR]] = 1e-7 * C * max(ws, 1.0)
    steps[frb.I_WR] = 1e-7 * max(abs(y[pm.W_R]), 1.0)
    dL = np.empty((frb.N_LOADS, frb.N_INPUTS))
    st = frb.BearingState(
        float(y[pm.X_S]), float(y[pm.Y_S]), 0.0, 0.0, float(ws), float(y[pm.X_R]), float(y[pm.Y_R]), 0.0, 0.0, float(y[pm.W_R])
    )
    load_jacobian = frb.calls_for(dispatch.method_of(fi)).load_jacobian
    load_jacobian(fi, fo, tmeta, tdata, case.drag, st, steps, dL, np.empty(frb.N_LOADS), False)
    return eq, dL


COEFFICIENTS = ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")


def film_coefficients(dL):
    """The eight stiffness (N/m) and damping (N s/m) coefficients of each film of an FRB from its
    load derivatives ``dL`` (:func:`frb_jacobian`), ring speed held at its steady value:

        inner film, on the journal against the journal's motion relative to the ring:
            k_ij = -d F_s,i / d x_s,j,   c_ij = -d F_s,i / d v_s,j
        outer film, on the ring against the ring's motion in the housing (the ring's load is the
        outer film's minus the inner film's, so the outer film's force is F_r + F_s):
            k_ij = -d (F_r + F_s)_i / d x_r,j,   c_ij likewise in v_r

    Returns {"inner": {kxx, ..., cyy}, "outer": {...}} (x along gravity, y 90 degrees ahead in the
    direction of rotation); F = -[k] q - [c] q' for small motions, as rotordynamic tools take it."""
    s, r = (frb.L_FXS, frb.L_FYS), (frb.L_FXR, frb.L_FYR)
    inner = {"x": (frb.I_XS, frb.I_VXS), "y": (frb.I_YS, frb.I_VYS)}
    outer = {"x": (frb.I_XR, frb.I_VXR), "y": (frb.I_YR, frb.I_VYR)}
    out = {"inner": {}, "outer": {}}
    for a, ra, sa in (("x", r[0], s[0]), ("y", r[1], s[1])):
        for b in ("x", "y"):
            qi, vi = inner[b]
            out["inner"][f"k{a}{b}"] = float(-dL[sa, qi])
            out["inner"][f"c{a}{b}"] = float(-dL[sa, vi])
            qo, vo = outer[b]
            out["outer"][f"k{a}{b}"] = float(-(dL[ra, qo] + dL[sa, qo]))
            out["outer"][f"c{a}{b}"] = float(-(dL[ra, vo] + dL[sa, vo]))
    return {f: {k: out[f][k] for k in COEFFICIENTS} for f in out}


def bearing_coefficients(case, rpms, tables=None):
    """Per FRB and film the eight coefficients against speed: {"rpm": (m,), "frbs": [{"inner":
    {kxx: (m,), ...}, "outer": {...}}, ...]}; what :func:`to_ross` turns into ROSS's
    ``BearingElement`` arguments."""
    rpms = np.asarray(rpms, float)
    per = []
    for k in range(len(case.frbs)):
        rows = [film_coefficients(frb_jacobian(case, rpm, k, tables)[1]) for rpm in rpms]
        per.append({f: {c: np.array([r[f][c] for r in rows]) for c in COEFFICIENTS} for f in ("inner", "outer")})
    return {"rpm": rpms, "frbs": per}


def to_ross(coefficients, k=0, film="inner"):
    """Keyword arguments of ROSS's ``BearingElement(n=..., **kwargs)`` for one film of FRB k:
    kxx, kxy, kyx, kyy (N/m), cxx, cxy, cyx, cyy (N s/m) as lists over ``frequency`` (rad/s, the
    shaft speed). In ROSS the FRB is two elements in series: the inner film linking the shaft node
    to a point mass carrying the ring (``n_link``), the outer film from that point mass to ground.
    frbfast's x is the gravity direction: map the axes to the ROSS model's own."""
    c = coefficients["frbs"][k][film]
    d = {name: c[name].tolist() for name in COEFFICIENTS}
    d["frequency"] = (coefficients["rpm"] * params.RPM).tolist()
    return d


OVERDAMPED_ZETA = 0.9  # a mode this damped is a film's overdamped mode, not a natural frequency
MAC_MIN = 0.5  # a mode continues a branch only if their shapes agree this well


def campbell(case, rpms, f_max_hz=None, tables=None):
    """Campbell diagram of the rotor on its linearised FRBs, modes tracked across speeds.

    At each speed (RPM) the damped modes up to ``f_max_hz`` (default 1.25 x the top shaft speed's
    frequency) are found (:meth:`frbfast.models.beam.Rotor.modes`, shapes expanded to the physical
    DOF and the rings) and joined to the branches of the previous speed by their shapes: the
    assignment maximising the modal assurance criterion MAC = |u^H v|^2 / (|u|^2 |v|^2) (scipy's
    linear_sum_assignment), a pair continuing a branch only if MAC >= MAC_MIN. A forward and a
    backward branch that cross keep their names, because their shapes (x + i y against x - i y)
    are orthogonal. Modes damped beyond OVERDAMPED_ZETA are flagged: film modes, not natural
    frequencies.

    Returns {"rpm": (m,), "f_max_hz", "branches": [{"freq_hz": (m,), "zeta": (m,), "log_dec": (m,),
    "direction": [m texts], "overdamped": (m,) bool}, ...]} with NaN where a branch is absent.
    """
    rpms = np.asarray(rpms, float)
    f_max = params.positive("f_max_hz", f_max_hz if f_max_hz is not None else 1.25 * rpms.max() / 60.0, "Hz")

    def modes_at(rpm):
        lin, _ = linearised(case, rpm, tables)
        f, z, d, vec = lin.modes(rpm * params.RPM)
        return f, z, d, physical_shapes(case, vec)

    return {"rpm": rpms, "f_max_hz": f_max, "branches": track_branches(rpms, modes_at, f_max)}


def campbell_record(case, cb, coefficients):
    """The Campbell diagram ``cb`` (:func:`campbell`) and the bearings' ``coefficients``
    (:func:`bearing_coefficients`) of a rotor case as plain JSON values (null where a branch or a
    coefficient is absent): what ``frbfast campbell`` writes as campbell.json."""
    nan = lambda a: [float(x) if np.isfinite(x) else None for x in a]
    return {
        "rpm": cb["rpm"].tolist(),
        "f_max_hz": cb["f_max_hz"],
        "overdamped_zeta": OVERDAMPED_ZETA,
        "branches": [
            {
                "freq_hz": nan(b["freq_hz"]),
                "zeta": nan(b["zeta"]),
                "log_dec": nan(b["log_dec"]),
                "direction": b["direction"],
                "overdamped": b["overdamped"].tolist(),
            }
            for b in cb["branches"]
        ],
        "bearing_coefficients": {
            "rpm": coefficients["rpm"].tolist(),
            "units": "N/m, N s/m; x along gravity",
            "frbs": [{f: {c: nan(v) for c, v in film.items()} for f, film in b.items()} for b in coefficients["frbs"]],
        },
        "ring_rotation": [c.ring.ring_rotation for c in case.frbs],
        "rotor": case.rotor.description,
        "notes": list(case.notes),
    }


def track_branches(rpms, modes_at, f_max_hz):
    """Branches of modes across speeds (see :func:`campbell`): ``modes_at(rpm)`` gives (freq_hz,
    zeta, directions, shapes (dof, modes)) at one speed; modes above ``f_max_hz`` are left out."""
    from scipy.optimize import linear_sum_assignment

    m = len(rpms)
    branches, last = [], []  # last: per branch (shape, index of the speed it was last seen at)
    for i, rpm in enumerate(rpms):
        f, z, d, vec = modes_at(rpm)
        keep = f <= f_max_hz
        f, z, vec = f[keep], z[keep], vec[:, keep]
        d = [x for x, k in zip(d, keep) if k]
        live = [b for b in range(len(branches)) if last[b][1] == i - 1]
        taken = {}
        if live and f.size:
            mac = np.array([[_mac(last[b][0], vec[:, j]) for j in range(f.size)] for b in live])
            rows, cols = linear_sum_assignment(-mac)
            taken = {j: live[r] for r, j in zip(rows, cols) if mac[r, j] >= MAC_MIN}
        for j in range(f.size):
            if j not in taken:
                branches.append({"freq_hz": np.full(m, np.nan), "zeta": np.full(m, np.nan), "direction": [""] * m})
                last.append(None)
                taken[j] = len(branches) - 1
            b = branches[taken[j]]
            b["freq_hz"][i], b["zeta"][i], b["direction"][i] = f[j], z[j], d[j]
            last[taken[j]] = (vec[:, j], i)
    for b in branches:
        zeta = b["zeta"]
        b["log_dec"] = 2 * np.pi * zeta / np.sqrt(np.maximum(1 - zeta**2, 1e-300))
        b["overdamped"] = np.nan_to_num(zeta, nan=0.0) >= OVERDAMPED_ZETA
    branches.sort(key=lambda b: np.nanmin(b["freq_hz"]))
    return branches


def physical_shapes(case, vec):
    """Mode shapes over the linearised rotor's coordinates (rotor, then the rings' x, y) expanded to
    the physical DOF of a reduced rotor (:meth:`frbfast.models.beam.Rotor.physical`), rings kept."""
    n = case.rotor.n
    return np.vstack([case.rotor.physical() @ vec[:n], vec[n:]])


def _mac(u, v):
    den = np.vdot(u, u).real * np.vdot(v, v).real
    return float(abs(np.vdot(u, v)) ** 2 / den) if den > 0 else 0.0
