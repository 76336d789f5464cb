"""One floating ring bearing: couples its two films and its ring to any rotor's bearing DOF.

The rotor supplies the journal's position, velocity and speed at the bearing; this module
returns the force on the journal, the force on the ring and the torque on the ring [B.21]:

    journal:  F_s = F_inner + D_inner                       (pressure + drag, on the inner body)
    ring:     F_r = -(F_inner + D_inner) + F_outer + D_outer
    ring:     T_r = T_outer-body(inner film) + T_inner-body(outer film)     [2.13]-[2.14]

The inner film lies between the shaft (inner body) and the ring; the outer film between the
ring (inner body) and the fixed housing. Gravity and unbalance belong to the rotor model.
"""

import numpy as np
from numba import njit

from ..film import kernel as fk

# loads
L_FXS, L_FYS, L_FXR, L_FYR, L_TR = range(5)
N_LOADS = 5


@njit(cache=True)
def frb_loads(fi, fo, tmeta, tdata, drag, xs, ys, vxs, vys, ws, xr, yr, vxr, vyr, wr, loads, oi, oo):
    """Loads of one FRB into ``loads`` (N_LOADS); film outputs into ``oi`` (inner), ``oo`` (outer).

    Positions in m (housing frame), velocities in m/s, speeds in rad/s. drag: include the
    traction forces (True) or only the torques (False).
    """
    fk.film_outputs(fi, tmeta, tdata, xs - xr, ys - yr, vxs - vxr, vys - vyr, ws, wr, oi)
    fk.film_outputs(fo, tmeta, tdata, xr, yr, vxr, vyr, wr, 0.0, oo)
    fxs = oi[fk.O_FX]
    fys = oi[fk.O_FY]
    fxr = oo[fk.O_FX]
    fyr = oo[fk.O_FY]
    if drag:
        fxs += oi[fk.O_DX]
        fys += oi[fk.O_DY]
        fxr += oo[fk.O_DX]
        fyr += oo[fk.O_DY]
    loads[L_FXS] = fxs
    loads[L_FYS] = fys
    loads[L_FXR] = fxr - fxs
    loads[L_FYR] = fyr - fys
    loads[L_TR] = oi[fk.O_TOUT] + oo[fk.O_TIN]


@njit(cache=True)
def outputs_along(fi, fo, tmeta, tdata, drag, ws, y, idx):
    """Film outputs of one FRB along a trajectory: (m, 2, N_OUT) for the inner and the outer film.

    ws (m,) shaft speed (rad/s) at each sample; y (m, n_state) the states; idx (9,) the state
    indices of the journal's and the ring's (x, y, vx, vy), in frb_loads order, and the ring speed.
    """
    m = ws.size
    res = np.empty((m, 2, fk.N_OUT))
    ld = np.empty(N_LOADS)
    for i in range(m):
        yi = y[i]
        frb_loads(fi, fo, tmeta, tdata, drag, yi[idx[0]], yi[idx[1]], yi[idx[2]], yi[idx[3]], ws[i],
                  yi[idx[4]], yi[idx[5]], yi[idx[6]], yi[idx[7]], yi[idx[8]], ld, res[i, 0], res[i, 1])
    return res


# inputs of frb_loads that the loads depend on, in argument order (ws is prescribed by the rotor)
(I_XS, I_YS, I_VXS, I_VYS, I_XR, I_YR, I_VXR, I_VYR, I_WR) = range(9)
N_INPUTS = 9


@njit(cache=True)
def _film_columns(fp, tmeta, tdata, q, steps, base, dout):
    """Forward differences of one film's outputs in its inputs q = (dx, dy, vx, vy, w_in, w_out):
    dout[k, j] = d out_k / d q_j for the inputs j with steps[j] > 0 (others left untouched)."""
    pert = np.empty(fk.N_OUT)
    qq = q.copy()
    for j in range(6):
        h = steps[j]
        if h <= 0.0:
            continue
        qq[j] = q[j] + h
        h = qq[j] - q[j]
        fk.film_outputs(fp, tmeta, tdata, qq[0], qq[1], qq[2], qq[3], qq[4], qq[5], pert)
        for k in range(fk.N_OUT):
            dout[k, j] = (pert[k] - base[k]) / h
        qq[j] = q[j]


@njit(cache=True)
def _film_derivatives(fp, tmeta, tdata, q, steps, base, dout):
    """One film's d out / d q: analytic from the table where it applies, else forward differences."""
    if fk.film_jacobian(fp, tmeta, tdata, q[0], q[1], q[2], q[3], q[4], q[5], base, dout):
        return
    fk.film_outputs(fp, tmeta, tdata, q[0], q[1], q[2], q[3], q[4], q[5], base)
    _film_columns(fp, tmeta, tdata, q, steps, base, dout)


@njit(cache=True)
def frb_load_jacobian(fi, fo, tmeta, tdata, drag, xs, ys, vxs, vys, ws, xr, yr, vxr, vyr, wr, steps, dL):
    """d loads / d inputs (N_LOADS, N_INPUTS), film by film.

    Each film's derivatives in its own inputs come from the table's B-spline derivatives
    (:func:`frbfast.film.kernel.film_jacobian`, one table evaluation per film) or, where that does
    not apply (exact or rectangle film, a centred film, V = 0), from forward differences in its
    five varying inputs (relative position and velocity, ring speed): 6 film evaluations.
    ``steps`` (N_INPUTS) are the difference steps of the inputs; a relative input (shaft minus
    ring) uses the larger of its two steps. The chain rule is exact: the inner film sees
    (xs - xr, ys - yr, vxs - vxr, vys - vyr, ws, wr), the outer film (xr, yr, vxr, vyr, wr, 0).
    """
    oi = np.empty(fk.N_OUT)
    oo = np.empty(fk.N_OUT)
    qi = np.array([xs - xr, ys - yr, vxs - vxr, vys - vyr, ws, wr])
    qo = np.array([xr, yr, vxr, vyr, wr, 0.0])
    hi = np.array([max(steps[I_XS], steps[I_XR]), max(steps[I_YS], steps[I_YR]),
                   max(steps[I_VXS], steps[I_VXR]), max(steps[I_VYS], steps[I_VYR]), 0.0, steps[I_WR]])
    ho = np.array([steps[I_XR], steps[I_YR], steps[I_VXR], steps[I_VYR], steps[I_WR], 0.0])
    di = np.zeros((fk.N_OUT, 6))
    do = np.zeros((fk.N_OUT, 6))
    _film_derivatives(fi, tmeta, tdata, qi, hi, oi, di)
    _film_derivatives(fo, tmeta, tdata, qo, ho, oo, do)
    # shaft load Fs = F_inner (+ D_inner), functions of qi
    fsx = np.empty(6)
    fsy = np.empty(6)
    frx = np.empty(5)
    fry = np.empty(5)
    for j in range(6):
        fsx[j] = di[fk.O_FX, j] + (di[fk.O_DX, j] if drag else 0.0)
        fsy[j] = di[fk.O_FY, j] + (di[fk.O_DY, j] if drag else 0.0)
    for j in range(5):
        frx[j] = do[fk.O_FX, j] + (do[fk.O_DX, j] if drag else 0.0)
        fry[j] = do[fk.O_FY, j] + (do[fk.O_DY, j] if drag else 0.0)
    for r in range(N_LOADS):
        for c in range(N_INPUTS):
            dL[r, c] = 0.0
    # inner-film inputs: j = 0..3 relative position/velocity (+ for shaft, - for ring), j = 5 ring speed
    shaft_cols = (I_XS, I_YS, I_VXS, I_VYS)
    ring_cols = (I_XR, I_YR, I_VXR, I_VYR)
    for j in range(4):
        cs = shaft_cols[j]
        cr = ring_cols[j]
        dL[L_FXS, cs] += fsx[j]
        dL[L_FYS, cs] += fsy[j]
        dL[L_FXS, cr] -= fsx[j]
        dL[L_FYS, cr] -= fsy[j]
        dL[L_TR, cs] += di[fk.O_TOUT, j]
        dL[L_TR, cr] -= di[fk.O_TOUT, j]
        # outer film: inputs are the ring's own
        dL[L_FXR, cr] += frx[j]
        dL[L_FYR, cr] += fry[j]
        dL[L_TR, cr] += do[fk.O_TIN, j]
    dL[L_FXS, I_WR] += fsx[5]
    dL[L_FYS, I_WR] += fsy[5]
    dL[L_TR, I_WR] += di[fk.O_TOUT, 5] + do[fk.O_TIN, 4]
    dL[L_FXR, I_WR] += frx[4]
    dL[L_FYR, I_WR] += fry[4]
    # ring load F_r = -(F_inner + D_inner) + F_outer + D_outer
    for c in range(N_INPUTS):
        dL[L_FXR, c] -= dL[L_FXS, c]
        dL[L_FYR, c] -= dL[L_FYS, c]
