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
    its steady value (the ring's spin dynamics is left out of the linear model).
    """
    from dataclasses import replace as dc_replace

    rot = case.rotor
    loads = bearing_static_loads(rot, case.gravity)
    given = tables
    n = rot.n
    nf = len(case.frbs)
    pad = lambda A: np.pad(A, ((0, 2 * nf), (0, 2 * nf)))
    K, D, M, G = pad(rot.K), pad(rot.D), pad(rot.M), pad(rot.G)
    ws = rpm * params.RPM
    eqs = []
    for k, (c, (ix, iy), load) in enumerate(zip(case.frbs, rot.bearings, loads)):
        if not load > 0:
            raise params.ParameterError(f"rotor {rot.description!r}: FRB {k + 1} carries {load:g} N; the linear "
                                   "analysis needs a positive static load along +x (gravity)")
        pm_case = dc_replace(c, shaft=dc_replace(c.shaft, m_shaft=load / case.gravity),
                             film_method=case.film_method, options=case.options, drag=case.drag,
                             gravity=case.gravity)       # the rotor's shared run options
        tables = given
        if tables is None and case.film_method == "table":       # this FRB's films (finite: their sections)
            tables = equilibrium.split_table(packing.run_tables([c.geometry], case.options, case.film_method))
        tmeta, tdata = tables if tables is not None else (dispatch.NO_TABLE, dispatch.NO_TABLE)
        eq = equilibrium.solve(pm_case, rpm, tables=tables)
        eqs.append(eq)
        y = eq.state()
        offsets = packing.finite_offsets([c.geometry], case.options, case.film_method)[0]
        fi, fo = packing.frb_films(c.geometry, case.options, method=case.film_method, finite_offsets=offsets)
        steps = np.empty(frb.N_INPUTS)
        C = c.geometry.C_inner
        steps[:] = 1e-7 * C
        steps[[frb.I_VXS, frb.I_VYS, frb.I_VXR, frb.I_VYR]] = 1e-7 * C * max(ws, 1.0)
        steps[frb.I_WR] = 1e-7 * max(abs(y[8]), 1.0)
        dL = np.empty((frb.N_LOADS, frb.N_INPUTS))
        frb.frb_load_jacobian(fi, fo, tmeta, tdata, case.drag, y[0], y[1], 0.0, 0.0, ws, y[2], y[3], 0.0, 0.0,
                              y[8], steps, dL, np.empty(frb.N_LOADS), False)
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
    lin = beam.Rotor(M=M, D=D, K=K, G=G, dof=list(rot.dof) + rings, bearings=rot.bearings,
                     gravity=np.concatenate([rot.gravity, z2]), unbalance_x=np.concatenate([rot.unbalance_x, z2]),
                     unbalance_y=np.concatenate([rot.unbalance_y, z2]), z=rot.z,
                     description=f"{rot.description}, FRBs linearised at {rpm:g} RPM")
    return lin, tuple(eqs)


def campbell(case, rpms, n_modes=6, tables=None):
    """Campbell diagram of the rotor on its linearised FRB: for each speed (RPM) the damped
    natural frequencies (Hz), damping ratios and whirl directions of the lowest ``n_modes``.
    Returns a dict of arrays: rpm (m,), freq_hz (m, n_modes), zeta (m, n_modes), direction
    (m lists)."""
    F, Z, W = [], [], []
    for rpm in rpms:
        lin, _ = linearised(case, rpm, tables)
        f, z, d, _ = lin.modes(rpm * params.RPM, n_modes=n_modes)
        F.append(np.pad(f, (0, n_modes - len(f)), constant_values=np.nan))
        Z.append(np.pad(z, (0, n_modes - len(z)), constant_values=np.nan))
        W.append(list(d) + [""] * (n_modes - len(d)))
    return {"rpm": np.asarray(rpms, float), "freq_hz": np.array(F), "zeta": np.array(Z), "direction": W}
