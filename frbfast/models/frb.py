"""One floating ring bearing: couples its two films and its ring to any rotor's bearing DOF.

The rotor supplies the journal's position, velocity and speed at the bearing; this module
returns the force on the journal, the force on the ring and the torque on the ring [B.21]:

    journal:  F_s = F_inner + D_inner                       (pressure + drag, on the inner body)
    ring:     F_r = -(F_inner + D_inner) + F_outer + D_outer
    ring:     T_r = T_outer-body(inner film) + T_inner-body(outer film)     [2.13]-[2.14]

The inner film lies between the shaft (inner body) and the ring; the outer film between the
ring (inner body) and the fixed housing. Gravity and unbalance belong to the rotor model.
"""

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
