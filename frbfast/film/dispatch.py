"""One short-bearing film: physical state -> forces, torques, drag and pressures (compiled).

Conventions (docs/frb-model.md sections 1-4). The film lies between an inner body and an outer body; the
inner body's centre sits at (dx, dy) relative to the outer body's and moves at (vx, vy)
relative to it; the surfaces turn at w_inner and w_outer (rad/s, +z). The film thickness is
``h = C + dx cos(theta) + dy sin(theta)``, so a body displaced to +x has its smallest gap at
theta = pi, and the surfaces move towards increasing theta when w > 0.

With (dx, dy) = e (cos phi, sin phi), eps = e / C and the wedge speed wbar,

    u = ((vx + dy wbar) / C, (vy - dx wbar) / C) = V (cos(phi + alpha), sin(phi + alpha)),
    P0 = 3 mu L^2 V / (2 C^2),    lambda = dp_c / P0,

so V and alpha are defined without dividing by e (the centred film is regular). Outputs:

    pressure force on the inner body      F_r, F_t = mu R L^3 V / C^2 * (G_n, G_t)     [B.19-B.20]
    shear torque on the inner body        T_in  = -mu du R_in^2  L J / C  - (e/2) (R_in/R)^2 F_t    [2.13-2.14]
    shear torque on the outer body        T_out = +mu du R_out^2 L J / C  - (e/2) (R_out/R)^2 F_t

The first terms are the Couette shear (the thesis's torques, option torque = "couette"); the second
the pressure-gradient (Poiseuille) shear, -(h/2) dp/dx on either surface, whose integral is closed
form by parts: int int h dp/dtheta = e int int p sin(theta - phi) (h = C + e cos(theta - phi)), so
that T_p = -(r^2 / R) (e/2) int int p sin(theta - phi) dtheta dz = -(e/2) (r/R)^2 F_t for any pressure
field, short or finite, cavitated or not (docs/frb-model.md section 4). Their sum is the load couple
-e F_t = -e W sin(attitude), to O((C/R)^2).
    drag (traction) force on inner body   D_r, D_t = -mu du R L / C * (K_n, K_t)
    peak pressure                          p_a + P0 max(-g);  lowest  p_a + max(-P0 max g, -dp_c)

with du = w_in R_in - w_out R_out, R the mean radius, R_in = R - C/2, R_out = R + C/2; (r, t)
the radial and tangential unit vectors of phi. The drag is the traction integral
``int tau (sin theta, -cos theta) R dz dtheta`` (the thesis's [B.31-B.32] omit the area R L).
The outer body gets minus the inner body's pressure and drag forces.
"""

import functools
import math
from collections import namedtuple

import numpy as np
from numba import njit

from ..numba_cache import own_name
from ..stack import stack_empty
from . import exact, shape, table_kernel
from .exact import IDX_GN, IDX_GT, IDX_J, IDX_KN, IDX_KT, N_INTEGRALS

# the packed film parameters' layout and codes (frbfast.film.layout), here for the models that read them
from .layout import METHOD_FINITE, METHOD_TABLE, P_C, P_DPC, P_L, P_METHOD, P_MU, P_PA, P_R, P_SHEAR, P_TORQUE, P_WEDGE
from .layout import SHEAR_FULL, TORQUE_FULL, WEDGE_THESIS
from .layout import METHOD_EXACT, METHOD_RECTANGLE, METHOD_RECTANGLE_FC, N_FILM_PARAMS, P_FOFF, P_NRECT, P_SEAL  # noqa: F401
from .layout import SHEAR_CAVITATED, TORQUE_COUETTE, WEDGE_MEAN  # noqa: F401
from .kernels import integrals_of, table_integrals_of

# outputs
(O_FX, O_FY, O_DX, O_DY, O_TIN, O_TOUT, O_PMAX, O_PMIN, O_EPS, O_V, O_LAM, O_ALPHA) = range(12)
N_OUT = 12
NO_TABLE = np.zeros(1)  # tmeta / tdata placeholder for the exact and rectangle methods

FilmMotion = namedtuple("FilmMotion", ("dx", "dy", "vx", "vy", "w_inner", "w_outer"))
FilmMotion.__doc__ = """What one film's outputs depend on, its inputs q in this order: the inner body's centre relative to
the outer body's (dx, dy, m) and its velocity relative to it (vx, vy, m/s), the inner and the outer surface's
speeds (w_inner, w_outer, rad/s, +z). An FRB's inner film: the journal relative to the ring, the journal's and
the ring's speeds; its outer film: the ring in the housing, the ring's speed and 0
(:func:`frbfast.models.frb.inner_motion`, :func:`~frbfast.models.frb.outer_motion`). Compiled code takes it
as one argument (where the call is inlined, as in the models' right-hand sides, the machine code is that of six
floats); calls from Python give floats (an int would compile another specialisation), or equal-length arrays
for :func:`film_outputs_batch`."""


def method_of(fp):
    """The METHOD_* code of a packed film (what the compiled film functions take as ``method``)."""
    return int(fp[P_METHOD])


@njit(cache=True, fastmath=False)
def wedge_speed(w_inner, w_outer, mode):
    """Wedge speed wbar (rad/s): mean (w_I + w_O)/2, or the thesis's (w_I - w_O)/2 [2.3]."""
    if mode == WEDGE_THESIS:
        return 0.5 * (w_inner - w_outer)
    return 0.5 * (w_inner + w_outer)


@njit(cache=True, fastmath=False)
def film_state(C, dx, dy, vx, vy, wbar):
    """(eps, cos phi, sin phi, V, alpha, cos alpha, sin alpha) of a film: eccentricity ratio, the
    attitude phi (rad), squeeze-wedge speed V (1/s) and its angle alpha (rad, in (-pi, pi])
    relative to the displacement, u = ((vx + dy wbar) / C, (vy - dx wbar) / C)."""
    eps = math.hypot(dx, dy) / C
    phi = math.atan2(dy, dx)
    ux = (vx + dy * wbar) / C
    uy = (vy - dx * wbar) / C
    V = math.hypot(ux, uy)
    alpha = shape.wrap_angle(math.atan2(uy, ux) - phi)
    return eps, math.cos(phi), math.sin(phi), V, alpha, math.cos(alpha), math.sin(alpha)


@njit(cache=True, fastmath=False)
def film_lambda(fp, V):
    """lambda = dp_c / P0 with P0 = 3 mu L^2 V / (2 C^2); 0 in the literal-thesis mode."""
    dpc = fp[P_DPC]
    if dpc <= 0.0:
        return 0.0
    P0 = 1.5 * fp[P_MU] * fp[P_L] ** 2 * V / fp[P_C] ** 2
    if P0 <= 0.0:
        return np.inf
    return dpc / P0


@njit(cache=True, fastmath=False)
def assemble(fp, eps, cph, sph, V, alpha, lam, I, gmax, gmin, w_inner, w_outer, out):
    """Physical outputs from the dimensionless integrals I (see module docstring); cph, sph =
    cos(phi), sin(phi). I may alias out's tail: it is read before anything is written."""
    C = fp[P_C]
    L = fp[P_L]
    R = fp[P_R]
    mu = fp[P_MU]
    dpc = fp[P_DPC]
    gn = I[IDX_GN]
    gt = I[IDX_GT]
    J = I[IDX_J]
    Kn = I[IDX_KN]
    Kt = I[IDX_KT]
    kp = mu * R * L**3 * V / C**2
    fr = kp * gn
    ft = kp * gt
    out[O_FX] = fr * cph - ft * sph
    out[O_FY] = fr * sph + ft * cph
    if int(fp[P_SHEAR]) == SHEAR_FULL:
        J, Kt = exact.full_film_shear(eps, math.sqrt((1.0 - eps) * (1.0 + eps)))
        Kn = 0.0
    r_in = R - 0.5 * C
    r_out = R + 0.5 * C
    du = w_inner * r_in - w_outer * r_out
    out[O_TIN] = -mu * du * r_in * r_in * L * J / C
    out[O_TOUT] = mu * du * r_out * r_out * L * J / C
    if int(fp[P_TORQUE]) == TORQUE_FULL:
        tp = -0.5 * eps * C * ft / (R * R)  # pressure-gradient torque per r^2
        out[O_TIN] += tp * r_in * r_in
        out[O_TOUT] += tp * r_out * r_out
    kd = -mu * du * R * L / C
    dr = kd * Kn
    dt = kd * Kt
    out[O_DX] = dr * cph - dt * sph
    out[O_DY] = dr * sph + dt * cph
    P0 = 1.5 * mu * L * L * V / (C * C)
    if math.isnan(gmin):  # pressures not asked for (a right-hand side's call)
        out[O_PMAX] = np.nan
        out[O_PMIN] = np.nan
    else:
        out[O_PMAX] = fp[P_PA] + P0 * max(-gmin, 0.0)
        out[O_PMIN] = fp[P_PA] - min(P0 * max(gmax, 0.0), max(dpc, 0.0))
    out[O_EPS] = eps
    out[O_V] = V
    out[O_LAM] = lam
    out[O_ALPHA] = alpha


@njit(cache=True, fastmath=False, inline="always")
def motion_of(q):
    """The :class:`FilmMotion` of an array (or tuple) q = (dx, dy, vx, vy, w_inner, w_outer)."""
    return FilmMotion(q[0], q[1], q[2], q[3], q[4], q[5])


@njit(cache=True, fastmath=False)
def film_core(fp, tmeta, tdata, motion, out, pressures, method):
    """All outputs of one film in ``motion`` (a :class:`FilmMotion`) into ``out`` (length N_OUT); the
    peak pressures only if asked.

    ``method`` is the film's METHOD_* code (fp[P_METHOD]). As a compile-time constant (a model's
    functions pass it so) numba compiles each method's chain on its own, with only that method's
    kernel (:func:`integrals_of`); as a run-time integer (a call from Python) one chain holds every
    kernel and chooses by its value (Python calls :func:`calls_for`'s functions instead)."""
    dx, dy, vx, vy, w_inner, w_outer = motion
    wbar = wedge_speed(w_inner, w_outer, int(fp[P_WEDGE]))
    eps, cph, sph, V, alpha, ca, sa = film_state(fp[P_C], dx, dy, vx, vy, wbar)
    if not eps < 1.0:
        for k in range(N_OUT):
            out[k] = np.nan
        out[O_EPS] = eps
        return
    lam = film_lambda(fp, V)
    I = out[N_OUT - N_INTEGRALS :]  # scratch: assemble reads it before writing out
    gmax, gmin = integrals_of(method, fp, tmeta, tdata, eps, alpha, ca, sa, lam, cph, sph, I, pressures)
    if not pressures:
        gmin = np.nan
    assemble(fp, eps, cph, sph, V, alpha, lam, I, gmax, gmin, w_inner, w_outer, out)


@njit(cache=True, fastmath=False)
def film_outputs(fp, tmeta, tdata, motion, out, method):
    """All outputs of one film in ``motion`` (a :class:`FilmMotion`) into ``out`` (length N_OUT);
    ``method`` its METHOD_* code (:func:`film_core`).

    An eccentricity ratio >= 1 (contact) gives NaN outputs; callers check eps first.
    """
    film_core(fp, tmeta, tdata, motion, out, bool(True), method)


@njit(cache=True, fastmath=False)
def film_loads(fp, tmeta, tdata, motion, out, method):
    """:func:`film_outputs` without the peak pressures (NaN there): what a right-hand side needs,
    one table look-up (the bicubic min g) and its trigonometry cheaper."""
    film_core(fp, tmeta, tdata, motion, out, bool(False), method)


@njit(cache=True, fastmath=False)
def film_outputs_batch(fp, tmeta, tdata, motions, method):
    """Vectorised :func:`film_outputs`: ``motions`` a :class:`FilmMotion` of equal-length 1-D arrays."""
    dx, dy, vx, vy, w_inner, w_outer = motions
    n = dx.size
    res = np.empty((n, N_OUT))
    for i in range(n):
        film_outputs(fp, tmeta, tdata, FilmMotion(dx[i], dy[i], vx[i], vy[i], w_inner[i], w_outer[i]), res[i], method)
    return res


# outputs that carry loads (the Jacobian's rows) and the inputs q = (dx, dy, vx, vy, w_inner, w_outer)
N_LOAD_OUT = 6
N_FILM_INPUTS = 6
# what film_jacobian did: not applicable (nothing written); derivatives and load values from the
# table; derivatives from the table, values from its spline where the exact solver is the reference
JAC_NONE, JAC_TABLE, JAC_TABLE_SPLINE_VALUES = 0, 1, 2


@njit(cache=True, fastmath=False, inline="always")
def film_jacobian_core(fp, o, tmeta, tdata, motion, I, dI, method):
    """Load outputs O_FX..O_TOUT of one film in ``motion`` (a :class:`FilmMotion`) and their derivatives,
    analytic from the table, as tuples: (code, out, d) with out[k] the load output k < N_LOAD_OUT and
    d[k][j] = d out_k / d q_j for q = motion = (dx, dy, vx, vy, w_inner, w_outer).

    The film's parameters are fp[o:o + N_FILM_PARAMS] (an offset into a packed parameter vector,
    so that a model passes its own vector, not a view: every array argument and view costs numba
    two atomic reference-count operations per call); I (N_INTEGRALS) and dI (N_INTEGRALS, 3) are
    scratch for the table's values and derivatives; ``method`` the film's METHOD_* code
    (:func:`film_core`). Inlined into its callers: the results stay
    in registers. By the chain rule through z = (eps, alpha, V, phi) and du (lambda is a
    function of V) and the B-spline derivatives of the integrals
    (:func:`frbfast.film.table_kernel.integrals_grad`, the spline also in the cells the validity
    map sends to the exact solver: this Jacobian steers Newton iterations, it never enters the
    right-hand side). With c, s = cos phi, sin phi, e = eps C and u = (ux, uy) = V (cos psi, sin psi):

        d eps = (c d dx + s d dy) / C,          d phi = (-s d dx + c d dy) / e,
        d ux = (d vx + wbar d dy + dy d wbar) / C,   d uy = (d vy - wbar d dx - dx d wbar) / C,
        d V = cos psi d ux + sin psi d uy,    d alpha = (cos psi d uy - sin psi d ux) / V - d phi,
        d lambda / d V = -lambda / V,   d du = r_in d w_inner - r_out d w_outer,
        F = (mu R L^3 / C^2) V Rot(phi) (G_n, G_t),   d Rot(phi) x / d phi = Rot(phi) (-x_2, x_1),

    and likewise for the drag and the torques (module docstring): the outputs' partial
    derivatives in z and du first, then their products with the (sparse) d z / d q.
    code: JAC_NONE (out and d are zeros) where this does not apply: a method other than "table",
    eps < 1e-6 or > eps_top, or V = 0; the caller differences the film there. Otherwise JAC_TABLE,
    or JAC_TABLE_SPLINE_VALUES where the validity map sends the state to the exact solver: the
    load values are then the spline's, and a caller that needs the right-hand side's values
    takes them from :func:`film_outputs`.
    """
    dx, dy, vx, vy, w_inner, w_outer = motion
    C = fp[o + P_C]
    e = math.sqrt(dx * dx + dy * dy)
    eps = e / C
    mode = int(fp[o + P_WEDGE])
    wbar = wedge_speed(w_inner, w_outer, mode)
    ux = (vx + dy * wbar) / C
    uy = (vy - dx * wbar) / C
    V = math.sqrt(ux * ux + uy * uy)
    if (method != METHOD_TABLE and method != METHOD_FINITE) or not (1e-6 < eps <= tmeta[table_kernel.M_EPSTOP]) or not V > 0.0:
        z6 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        return JAC_NONE, z6, (z6, z6, z6, z6, z6, z6)
    iC = 1.0 / C
    iV = 1.0 / V
    ie = 1.0 / e
    c = dx * ie
    s = dy * ie
    cu = ux * iV
    su = uy * iV
    ca = (ux * c + uy * s) * iV  # cos alpha, sin alpha from the vectors (film_state's
    sa = (uy * c - ux * s) * iV  # trigonometric ones agree to rounding)
    alpha = math.atan2(sa, ca)
    L = fp[o + P_L]
    R = fp[o + P_R]
    mu = fp[o + P_MU]
    dpc = fp[o + P_DPC]
    lam = dpc / (1.5 * mu * L * L * V * iC * iC) if dpc > 0.0 else 0.0  # film_lambda
    exact_cell = table_integrals_of(method, fp, o, tmeta, tdata, eps, alpha, ca, sa, lam, I, dI)
    k0 = mu * R * L * L * L * iC * iC
    kp = k0 * V
    gn = I[IDX_GN]
    gt = I[IDX_GT]
    lam_v = -lam * iV  # d lambda / d V
    # integrals' partials in eps, alpha and V (through lambda)
    gn_e, gn_a, gn_v = dI[IDX_GN, 0], dI[IDX_GN, 1], dI[IDX_GN, 2] * lam_v
    gt_e, gt_a, gt_v = dI[IDX_GT, 0], dI[IDX_GT, 1], dI[IDX_GT, 2] * lam_v
    if int(fp[o + P_SHEAR]) == SHEAR_FULL:
        # shear over the whole film: the full-film closed forms of J, K_n = 0, K_t (functions of eps)
        sq = math.sqrt((1.0 - eps) * (1.0 + eps))
        Jv, kt = exact.full_film_shear(eps, sq)
        j_e, kt_e = exact.full_film_shear_grad(eps, sq)
        kn = 0.0
        j_a = j_v = kn_e = kn_a = kn_v = kt_a = kt_v = 0.0
    else:
        Jv, kn, kt = I[IDX_J], I[IDX_KN], I[IDX_KT]
        j_e, j_a, j_v = dI[IDX_J, 0], dI[IDX_J, 1], dI[IDX_J, 2] * lam_v
        kn_e, kn_a, kn_v = dI[IDX_KN, 0], dI[IDX_KN, 1], dI[IDX_KN, 2] * lam_v
        kt_e, kt_a, kt_v = dI[IDX_KT, 0], dI[IDX_KT, 1], dI[IDX_KT, 2] * lam_v
    r_in = R - 0.5 * C
    r_out = R + 0.5 * C
    du = w_inner * r_in - w_outer * r_out
    kd_du = -mu * R * L * iC  # d kd / d du
    kd = kd_du * du
    kt_in = -mu * r_in * r_in * L * iC
    kt_out = mu * r_out * r_out * L * iC
    fr0 = gn * c - gt * s  # Rot(phi) (G_n, G_t), and its phi-derivative Rot(phi) (-G_t, G_n)
    ft0 = gn * s + gt * c
    dr0 = kn * c - kt * s
    dt0 = kn * s + kt * c
    # partial derivatives of the outputs in (eps, alpha, V), in phi and in du: P[k] = (e, a, v, phi, du)
    fx = (kp * (gn_e * c - gt_e * s), kp * (gn_a * c - gt_a * s), k0 * fr0 + kp * (gn_v * c - gt_v * s), -kp * ft0, 0.0)
    fy = (kp * (gn_e * s + gt_e * c), kp * (gn_a * s + gt_a * c), k0 * ft0 + kp * (gn_v * s + gt_v * c), kp * fr0, 0.0)
    gx = (kd * (kn_e * c - kt_e * s), kd * (kn_a * c - kt_a * s), kd * (kn_v * c - kt_v * s), -kd * dt0, kd_du * dr0)
    gy = (kd * (kn_e * s + kt_e * c), kd * (kn_a * s + kt_a * c), kd * (kn_v * s + kt_v * c), kd * dr0, kd_du * dt0)
    ti = (kt_in * du * j_e, kt_in * du * j_a, kt_in * du * j_v, 0.0, kt_in * Jv)
    to = (kt_out * du * j_e, kt_out * du * j_a, kt_out * du * j_v, 0.0, kt_out * Jv)
    tp_in = tp_out = 0.0
    if int(fp[o + P_TORQUE]) == TORQUE_FULL:
        # pressure-gradient torque -(e/2) (r/R)^2 F_t = c eps kp G_t (module docstring): its partials
        c_p = -0.5 * C / (R * R)
        tp_in = c_p * r_in * r_in
        tp_out = c_p * r_out * r_out
        pe = kp * (gt + eps * gt_e)
        pa = kp * eps * gt_a
        pv = eps * (k0 * gt + kp * gt_v)
        ti = (ti[0] + tp_in * pe, ti[1] + tp_in * pa, ti[2] + tp_in * pv, 0.0, ti[4])
        to = (to[0] + tp_out * pe, to[1] + tp_out * pa, to[2] + tp_out * pv, 0.0, to[4])
    # d z / d q: (d eps, d phi, d ux, d uy, d du) for q = (dx, dy, vx, vy, w_inner, w_outer)
    dwb_out = -0.5 if mode == WEDGE_THESIS else 0.5
    zq = (
        (c * iC, -s * ie, 0.0, -wbar * iC, 0.0),
        (s * iC, c * ie, wbar * iC, 0.0, 0.0),
        (0.0, 0.0, iC, 0.0, 0.0),
        (0.0, 0.0, 0.0, iC, 0.0),
        (0.0, 0.0, 0.5 * dy * iC, -0.5 * dx * iC, r_in),
        (0.0, 0.0, dwb_out * dy * iC, -dwb_out * dx * iC, -r_out),
    )
    d = (
        _output_row(fx, zq, cu, su, iV),
        _output_row(fy, zq, cu, su, iV),
        _output_row(gx, zq, cu, su, iV),
        _output_row(gy, zq, cu, su, iV),
        _output_row(ti, zq, cu, su, iV),
        _output_row(to, zq, cu, su, iV),
    )
    tq = eps * kp * gt
    out = (kp * fr0, kp * ft0, kd * dr0, kd * dt0, kt_in * du * Jv + tp_in * tq, kt_out * du * Jv + tp_out * tq)
    return (JAC_TABLE_SPLINE_VALUES if exact_cell else JAC_TABLE), out, d


@njit(cache=True, fastmath=False)
def _output_row(P, zq, cu, su, iV):
    """d out / d q_j (j = 0..5) of one output from its partials P = (e, a, v, phi, du) and the
    d z / d q columns zq (see :func:`film_jacobian_core`)."""
    return (
        _output_column(P, zq[0], cu, su, iV),
        _output_column(P, zq[1], cu, su, iV),
        _output_column(P, zq[2], cu, su, iV),
        _output_column(P, zq[3], cu, su, iV),
        _output_column(P, zq[4], cu, su, iV),
        _output_column(P, zq[5], cu, su, iV),
    )


@njit(cache=True, fastmath=False)
def _output_column(P, z, cu, su, iV):
    z_e, z_p, z_ux, z_uy, z_du = z
    z_v = cu * z_ux + su * z_uy
    z_a = (cu * z_uy - su * z_ux) * iV - z_p
    return P[0] * z_e + P[1] * z_a + P[2] * z_v + P[3] * z_p + P[4] * z_du


@njit(cache=True, fastmath=False)
def film_jacobian(fp, tmeta, tdata, motion, out, dout, method):
    """:func:`film_jacobian_core` into arrays: out[k] (k < N_LOAD_OUT) the load outputs O_FX..O_TOUT
    and dout[k, j] = d out_k / d q_j for q = motion (a :class:`FilmMotion`); returns the code
    (JAC_NONE: nothing written); ``method`` the film's METHOD_* code (:func:`film_core`)."""
    I = stack_empty(N_INTEGRALS)
    dI = stack_empty((N_INTEGRALS, 3))
    code, o6, d = film_jacobian_core(fp, int(0), tmeta, tdata, motion, I, dI, method)
    if code == JAC_NONE:
        return code
    for k in range(N_LOAD_OUT):
        out[k] = o6[k]
        dk = d[k]
        for j in range(N_FILM_INPUTS):
            dout[k, j] = dk[j]
    return code


FilmCalls = namedtuple("FilmCalls", ("outputs", "outputs_batch", "loads", "jacobian"))
FilmCalls.__doc__ = """:func:`film_outputs`, :func:`film_outputs_batch`, :func:`film_loads` and :func:`film_jacobian` for
calls from Python, without their ``method`` argument: the film method of :func:`calls_for` is a compile-time
constant in them."""


@functools.cache
def calls_for(method):
    """The :class:`FilmCalls` of the films' METHOD_* code ``method`` (:func:`method_of` of a packed film):
    what Python calls, so that a call compiles that method's film kernel alone. (A method passed from Python
    is a run-time value, for which numba compiles every film kernel: the exact solver with its sealed ends,
    the short and the finite table's kernels and the rectangle rule, :mod:`frbfast.film.kernels`.) Each
    function compiles on its first call, once per method, and is cached by numba as a model's functions are."""
    method = int(method)

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def outputs(fp, tmeta, tdata, motion, out):
        """:func:`film_outputs` of this method."""
        film_outputs(fp, tmeta, tdata, motion, out, method)

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def outputs_batch(fp, tmeta, tdata, motions):
        """:func:`film_outputs_batch` of this method."""
        return film_outputs_batch(fp, tmeta, tdata, motions, method)

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def loads(fp, tmeta, tdata, motion, out):
        """:func:`film_loads` of this method."""
        film_loads(fp, tmeta, tdata, motion, out, method)

    @njit(cache=True, fastmath=False)
    @own_name(f"method{method}")
    def jacobian(fp, tmeta, tdata, motion, out, dout):
        """:func:`film_jacobian` of this method; returns its code."""
        return film_jacobian(fp, tmeta, tdata, motion, out, dout, method)

    return FilmCalls(outputs, outputs_batch, loads, jacobian)
