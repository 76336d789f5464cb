"""Steady operating point of a point-mass FRB at constant shaft speed, solved directly.

Unknowns: the shaft centre relative to the ring (eps_inner, attitude_inner), the ring centre
(eps_outer, attitude_outer) and the ring speed ratio w_r / w_s. Equations (all velocities zero):

    F_s + m_s g e_x = 0,     F_r + m_r g e_x = 0,     T_r = 0,

with the FRB loads (pressure + drag when drag is on) of :mod:`frbfast.models.frb`. The
eccentricities are mapped by eps = 1 / (1 + exp(-z)) so that every iterate is a physical
state; scipy's hybrid Powell method solves, and Newton steps in the same variables polish to
machine precision. A rotating unbalance has no steady state and is ignored here.

A locked ring (a semi-floating ring bearing, ``ring_rotation = "locked"``) has w_r = 0 and an outer
film that is a squeeze-film damper: at rest it carries no load, so the ring has no steady position
of its own. Its operating point takes the ring centred, as the design analysis of a squeeze-film
damper linearises it about its centre (San Andres, "Squeeze film dampers: operation, models and
technical issues", Texas A&M Turbomachinery Laboratory notes, 2010), and solves the shaft's balance
F_s + m_s g e_x = 0 in the inner film alone (unknowns eps_inner, attitude_inner).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, asdict

import numpy as np
from scipy import optimize

from . import params
from .film import dispatch, packing
from .film.table_kernel import N_META
from .models import frb, point_mass


class EquilibriumError(RuntimeError):
    """The steady operating point could not be found."""


@dataclass
class Equilibrium:
    """Steady operating point (SI units; angles in degrees from +x, the gravity direction, towards +y).

    Attributes match the keys of :meth:`as_dict` (the ``frbfast equilibrium --json`` output).
    """

    shaft_speed_rpm: float
    eps_inner: float
    eps_outer: float
    attitude_inner_deg: float
    attitude_outer_deg: float
    ring_speed_rpm: float
    ring_speed_ratio: float
    force_inner_n: float  # pressure force (as in run-up summaries and RunupResult.film)
    force_outer_n: float
    load_inner_n: float  # pressure + drag force: what carries the shaft's weight
    load_outer_n: float
    peak_pressure_inner_pa: float
    peak_pressure_outer_pa: float
    torque_shaft_nm: float
    torque_ring_inner_film_nm: float
    torque_ring_outer_film_nm: float
    power_loss_inner_w: float
    power_loss_outer_w: float
    power_loss_w: float
    shaft_position_m: tuple
    ring_position_m: tuple
    residual: float
    formulation: dict

    def as_dict(self):
        d = asdict(self)
        d["shaft_position_m"] = list(self.shaft_position_m)
        d["ring_position_m"] = list(self.ring_position_m)
        return d

    def state(self):
        """The 9-state vector of :mod:`frbfast.models.point_mass` at this point."""
        w_r = self.ring_speed_rpm * params.RPM
        return np.array([*self.shaft_position_m, *self.ring_position_m, 0, 0, 0, 0, w_r], float)


def _sigmoid(z):
    return 1.0 / (1.0 + math.exp(-z)) if z > -700 else 0.0


def logit(e):
    return math.log(e / (1.0 - e))


def _unpack(x, Ci, Co):
    ei, pi_, eo, po, rho = x
    ei, eo = _sigmoid(ei), _sigmoid(eo)
    xr, yr = eo * Co * math.cos(po), eo * Co * math.sin(po)
    xs, ys = xr + ei * Ci * math.cos(pi_), yr + ei * Ci * math.sin(pi_)
    return xs, ys, xr, yr, rho


def _residual_fn(case, w_s, mp, fi, fo, tmeta, tdata):
    Ci, Co = fi[dispatch.P_C], fo[dispatch.P_C]
    g = case.gravity
    fscale = max((case.shaft.m_shaft + case.frb.ring.m_ring) * g, 1e-12)
    geo = case.frb.geometry
    tscale = 2 * math.pi * geo.mu_inner * geo.R_ring_inner**2 * geo.L_inner * w_s * geo.R_shaft / geo.C_inner
    tscale = max(tscale, 1e-30)
    ld = np.empty(frb.N_LOADS)
    oi = np.empty(dispatch.N_OUT)
    oo = np.empty(dispatch.N_OUT)
    drag = bool(case.drag)
    frb_loads = frb.calls_for(dispatch.method_of(fi)).loads

    def loads(x):
        xs, ys, xr, yr, rho = _unpack(x, Ci, Co)
        st = frb.BearingState(float(xs), float(ys), 0.0, 0.0, float(w_s), float(xr), float(yr), 0.0, 0.0, float(rho * w_s))
        frb_loads(fi, fo, tmeta, tdata, drag, st, ld, oi, oo, True)
        return ld, oi, oo

    def res(x):
        ld, _, _ = loads(x)
        return np.array(
            [
                (ld[frb.L_FXS] + case.shaft.m_shaft * g) / fscale,
                ld[frb.L_FYS] / fscale,
                (ld[frb.L_FXR] + case.frb.ring.m_ring * g) / fscale,
                ld[frb.L_FYR] / fscale,
                ld[frb.L_TR] / tscale,
            ]
        )

    return res, loads


def _guess_film(fp, tmeta, tdata, load, w_in, w_out):
    """Eccentricity and attitude of one film carrying ``load`` (N, along +x) alone."""
    out = np.empty(dispatch.N_OUT)
    C = fp[dispatch.P_C]
    film_outputs = dispatch.calls_for(dispatch.method_of(fp)).outputs

    def force(eps, phi):
        motion = dispatch.FilmMotion(eps * C * math.cos(phi), eps * C * math.sin(phi), 0.0, 0.0, float(w_in), float(w_out))
        film_outputs(fp, tmeta, tdata, motion, out)
        return out[dispatch.O_FX], out[dispatch.O_FY]

    def mag(eps):
        fx, fy = force(eps, 0.0)
        return math.hypot(fx, fy) - load

    lo, hi = 1e-4, 0.999
    if mag(lo) > 0:
        eps = lo
    elif mag(hi) < 0:
        eps = hi
    else:
        eps = optimize.brentq(mag, lo, hi, xtol=1e-12)
    fx, fy = force(eps, 0.0)
    phi = math.pi - math.atan2(fy, fx)  # rotate so the film force points to -x
    return eps, phi


def _initial_guess(case, w_s, fi, fo, tmeta, tdata):
    geo = case.frb.geometry
    ki = geo.mu_inner * geo.R_ring_inner**2 * geo.L_inner / geo.C_inner
    ko = geo.mu_outer * geo.R_ring_outer**3 * geo.L_outer / geo.C_outer
    rho = ki * geo.R_shaft / (ki * geo.R_ring_inner + ko)
    g = case.gravity
    ei, pi_ = _guess_film(fi, tmeta, tdata, case.shaft.m_shaft * g, w_s, rho * w_s)
    eo, po = _guess_film(fo, tmeta, tdata, (case.shaft.m_shaft + case.frb.ring.m_ring) * g, rho * w_s, 0.0)
    clip = lambda e: min(max(e, 1e-3), 0.995)
    return np.array([logit(clip(ei)), pi_, logit(clip(eo)), po, rho])


def _jacobian(res, x, h=1e-7):
    f0 = res(x)
    J = np.empty((f0.size, x.size))
    for k in range(x.size):
        dx = h * max(1.0, abs(x[k]))
        xp = x.copy()
        xp[k] += dx
        xm = x.copy()
        xm[k] -= dx
        J[:, k] = (res(xp) - res(xm)) / (2 * dx)
    return f0, J


def split_table(tab):
    """(tmeta, tdata) views of a run's packed table (:func:`frbfast.film.packing.run_tables`)."""
    return tab[:N_META], tab[N_META:]


def tables_of(case, tables=None):
    """The (tmeta, tdata) film tables a point-mass case's steady state reads: ``tables`` if given; else, for
    the film method "table", its FRB's table (a finite film's: the sections of its films' L/D); else None."""
    if tables is None and case.run.film == "table":
        return split_table(packing.run_tables([case.frb.geometry], case.options, case.run.film))
    return tables


def solve(case, rpm, x0=None, tables=None):
    """Steady operating point of ``case`` at ``rpm`` (see module docstring).

    Parameters
    ----------
    case : PointMassCase
    rpm : float             shaft speed (RPM)
    x0 : array, optional    starting point (z_inner, attitude_inner, z_outer, attitude_outer, ratio)
    tables : optional       packed (tmeta, tdata); default: the shipped table when the case's film
                            method is "table"

    Returns
    -------
    Equilibrium
    """
    rpm = params.check_real("rpm", rpm, unit="RPM", lo=0.0)
    if not isinstance(case, params.PointMassCase):
        raise params.ParameterError(
            f"case {getattr(case, 'name', case)!r}: equilibrium needs a point-mass case; "
            "for a rotor, `frbfast campbell CASE` solves each FRB's operating point and "
            "writes its coefficients"
        )
    if case.frb.thermal is not None:
        raise params.ParameterError(
            f"case {case.name!r} has an oil (thermal films): its steady state is "
            "frbfast.thermal.steady_state's (frbfast equilibrium solves it)"
        )
    w_s = rpm * params.RPM
    mp, fi, fo, _ = point_mass.pack(case)
    tables = tables_of(case, tables)
    tmeta, tdata = tables if tables is not None else (dispatch.NO_TABLE, dispatch.NO_TABLE)
    res, loads = _residual_fn(case, w_s, mp, fi, fo, tmeta, tdata)
    x = _initial_guess(case, w_s, fi, fo, tmeta, tdata) if x0 is None else np.asarray(x0, float)
    if case.frb.ring.locked:  # the ring centred and still: only the inner film's two unknowns
        full, res = _locked(res, x)
        x = full[:2]
    sol = optimize.root(res, x, method="hybr", options={"xtol": 1e-13, "maxfev": 4000})
    x = sol.x
    if not np.all(np.isfinite(res(x))) or np.max(np.abs(res(x))) > 1e-6:
        sol = optimize.root(res, x, method="lm", options={"xtol": 1e-14, "ftol": 1e-14, "maxiter": 4000})
        x = sol.x
    for _ in range(8):  # Newton polish
        f0, J = _jacobian(res, x)
        if np.max(np.abs(f0)) < 1e-14:
            break
        try:
            step = np.linalg.solve(J, -f0)
        except np.linalg.LinAlgError:
            break
        xn = x + step
        if np.max(np.abs(res(xn))) < np.max(np.abs(f0)):
            x = xn
        else:
            break
    r = float(np.max(np.abs(res(x))))
    if not math.isfinite(r) or r > 1e-8:
        raise EquilibriumError(
            f"no steady operating point found for case {case.name!r} at {rpm:g} RPM "
            f"(largest scaled residual {r:.3g}); the films may not carry the load "
            "at this speed"
        )
    if case.frb.ring.locked:
        x = np.concatenate([x, full[2:]])
    return _report(case, rpm, w_s, x, loads, fi, fo, r)


RING_CENTRED_Z = -800.0  # eps = sigmoid(z) = 0 exactly (see _sigmoid): the ring at the housing's centre


def _locked(res, x):
    """A locked ring's unknowns: the full vector with the ring centred (eps_outer 0) and still (ratio 0),
    and the residual of the shaft's balance alone in (z_inner, attitude_inner)."""
    full = np.array([x[0], x[1], RING_CENTRED_Z, 0.0, 0.0])

    def shaft_balance(xi):
        return res(np.concatenate([xi, full[2:]]))[:2]

    return full, shaft_balance


def _report(case, rpm, w_s, x, loads, fi, fo, r):
    xs, ys, xr, yr, rho = _unpack(x, fi[dispatch.P_C], fo[dispatch.P_C])
    ld, oi, oo = loads(x)
    w_r = rho * w_s
    t_shaft = oi[dispatch.O_TIN]
    t_ri = oi[dispatch.O_TOUT]
    t_ro = oo[dispatch.O_TIN]
    p_in = -(t_shaft * w_s + t_ri * w_r)
    p_out = -(t_ro * w_r)
    lin = math.hypot(
        oi[dispatch.O_FX] + (oi[dispatch.O_DX] if case.drag else 0.0),
        oi[dispatch.O_FY] + (oi[dispatch.O_DY] if case.drag else 0.0),
    )
    lout = math.hypot(
        oo[dispatch.O_FX] + (oo[dispatch.O_DX] if case.drag else 0.0),
        oo[dispatch.O_FY] + (oo[dispatch.O_DY] if case.drag else 0.0),
    )
    fin, fout = math.hypot(oi[dispatch.O_FX], oi[dispatch.O_FY]), math.hypot(oo[dispatch.O_FX], oo[dispatch.O_FY])
    return Equilibrium(
        shaft_speed_rpm=rpm,
        eps_inner=float(oi[dispatch.O_EPS]),
        eps_outer=float(oo[dispatch.O_EPS]),
        attitude_inner_deg=math.degrees(math.atan2(ys - yr, xs - xr)),
        attitude_outer_deg=math.degrees(math.atan2(yr, xr)),
        ring_speed_rpm=w_r / params.RPM,
        ring_speed_ratio=rho,
        force_inner_n=fin,
        force_outer_n=fout,
        load_inner_n=lin,
        load_outer_n=lout,
        peak_pressure_inner_pa=float(oi[dispatch.O_PMAX]),
        peak_pressure_outer_pa=float(oo[dispatch.O_PMAX]),
        torque_shaft_nm=float(t_shaft),
        torque_ring_inner_film_nm=float(t_ri),
        torque_ring_outer_film_nm=float(t_ro),
        power_loss_inner_w=float(p_in),
        power_loss_outer_w=float(p_out),
        power_loss_w=float(p_in + p_out),
        shaft_position_m=(xs, ys),
        ring_position_m=(xr, yr),
        residual=r,
        formulation=case.describe(),
    )
