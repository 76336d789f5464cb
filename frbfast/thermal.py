"""Lumped thermal model of a floating ring bearing: one mean temperature per film, the ring's temperature.

In the manner of the lumped thermohydrodynamic FRB models of the literature (San Andres and Kerth,
"Thermal effects on the performance of floating ring bearings for turbochargers", Proc. IMechE Part J
218 (2004) 437-450: a lumped-parameter energy balance per film that sets the film's effective
viscosity and the thermal growth of shaft, ring and housing). The equations are this module's own
(docs/frb-model.md section 11):

Each film f (inner: shaft in ring; outer: ring in housing) is well mixed at one mean temperature
T_f = (T_in + T_out) / 2, where T_in is the temperature of the oil entering it and T_out of the oil
leaving it. Its viscous power P_f (the power the surfaces put in, from the same film evaluation:
P = -(T_inner-body w_inner + T_outer-body w_outer), torques with their pressure-gradient part) leaves
with the oil that flows through it and into the surfaces around it:

    P_f = rho c_p Q_f (T_out - T_in) + sum_s h_s A_s (T_f - T_s)

    Q_f = 2 R L C V                                  side leakage of the short film's pressure zone
        + 2 pi R C^3 dp_s (1 + 1.5 eps^2) / (3 mu L)  supply-pressure flow (feed at mid-length)

(the side leakage is the edge flow -(h^3 / 12 mu) dp/dz integrated over the zone where the film
converges: the squeeze-and-wedge source C V cos(theta - phi - alpha) integrated over half a turn times L;
V the film's squeeze-and-wedge speed, for a steady film eps |wbar|). The entering oil mixes supply oil
and a fraction kappa (``hot_oil_carryover``) of the oil leaving, T_in = (1 - kappa) T_supply + kappa T_out,
so the supply oil carries away rho c_p (1 - kappa) Q_f (T_out - T_supply) and the balance reads

    P_f = G_f (T_f - T_supply) + sum_s h_s A_s (T_f - T_s),     G_f = 2 rho c_p Q_f (1 - kappa) / (1 + kappa).

Surfaces: the inner film touches the shaft (at ``shaft_temperature_c``) and the ring's bore, the outer
film the ring's outside and the housing (at ``housing_temperature_c``); A = 2 pi r L of each. The ring
exchanges heat with both films only, so at a steady state

    h A_ring,inner (T_inner - T_ring) + h A_ring,outer (T_outer - T_ring) = 0.

The viscosity of each film is the oil's at T_f (:mod:`frbfast.oils`). With ``thermal_growth`` the
clearances follow the temperatures of the parts from their cold values at ``reference_temperature_c``:

    C_inner = C_inner,0 + a_ring R_ring,inner (T_ring - T_ref) - a_shaft R_shaft (T_shaft - T_ref)
    C_outer = C_outer,0 + a_housing R_bore (T_housing - T_ref) - a_ring R_ring,outer (T_ring - T_ref)

:func:`steady_state` solves the film temperatures and the FRB's operating point
(:mod:`frbfast.equilibrium`) together; :func:`sweep` does so along a list of speeds.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace

import numpy as np
from scipy import optimize

from . import equilibrium, params
from .film import dispatch
from .params import ParameterError, check_real
from .thermal_params import H_DEFAULT, ThermalModel  # noqa: F401  (the thermal data, re-exported)


@dataclass
class ThermalEquilibrium:
    """A steady thermal operating point: temperatures (C), viscosities (Pa s), flows (m^3/s), heat (W),
    clearances (m) and the FRB's operating point at them (``mechanics``)."""

    shaft_speed_rpm: float
    temperature_inner_c: float
    temperature_outer_c: float
    temperature_inner_outlet_c: float
    temperature_outer_outlet_c: float
    temperature_ring_c: float
    mu_inner_pa_s: float
    mu_outer_pa_s: float
    power_loss_inner_w: float
    power_loss_outer_w: float
    flow_inner_m3_s: float
    flow_outer_m3_s: float
    flow_inner_supply_pressure_m3_s: float
    flow_outer_supply_pressure_m3_s: float
    heat_to_oil_w: float
    heat_to_shaft_w: float
    heat_to_housing_w: float
    heat_inner_to_ring_w: float
    C_inner_m: float
    C_outer_m: float
    energy_balance_residual_w: float
    ring_speed_ratio: float
    mechanics: equilibrium.Equilibrium
    thermal: dict

    def as_dict(self):
        d = {k: v for k, v in asdict(self).items() if k != "mechanics"}
        d["mechanics"] = self.mechanics.as_dict()
        return d


# ------------------------------------------------------------------------------- the pieces


def clearances(case, th, t_ring_c):
    """(C_inner, C_outer) (m) of the case's FRB at ring temperature t_ring_c (C) (module docstring)."""
    g = case.frb.geometry
    if not th.thermal_growth:
        return g.C_inner, g.C_outer
    dt_r = t_ring_c - th.reference_temperature_c
    ci = (
        g.C_inner
        + th.alpha_ring_per_k * g.R_ring_inner * dt_r
        - th.alpha_shaft_per_k * g.R_shaft * (th.t_shaft_c - th.reference_temperature_c)
    )
    co = (
        g.C_outer
        + th.alpha_housing_per_k * g.R_bore * (th.t_housing_c - th.reference_temperature_c)
        - th.alpha_ring_per_k * g.R_ring_outer * dt_r
    )
    for name, c in (("C_inner", ci), ("C_outer", co)):
        if not c > 0.0:
            raise ParameterError(
                f"thermal growth closes the {name} clearance ({c:.3g} m at a ring temperature of "
                f"{t_ring_c:.1f} C); check the alpha_*_per_k and the temperatures"
            )
    return ci, co


def case_at(case, th, t_inner_c, t_outer_c, t_ring_c):
    """The case with the films' viscosities (and, with thermal growth, clearances) at these temperatures.
    The ring's outer radius stays; with growth the shaft, bore and ring move as the clearances say."""
    ci, co = clearances(case, th, t_ring_c)
    g = replace(
        case.frb.geometry, mu_inner=th.oil.viscosity(t_inner_c), mu_outer=th.oil.viscosity(t_outer_c), C_inner=ci, C_outer=co
    )
    return case.with_options(geometry=g, thermal=None)


def film_flows(fp, eps, V, dp_supply):
    """(side leakage, supply-pressure flow) (m^3/s) of a packed film at eccentricity eps and
    squeeze-and-wedge speed V (1/s) (module docstring)."""
    C, L, R, mu = fp[dispatch.P_C], fp[dispatch.P_L], fp[dispatch.P_R], fp[dispatch.P_MU]
    q_side = 2.0 * R * L * C * abs(V)
    q_supply = 2.0 * math.pi * R * C**3 * dp_supply * (1.0 + 1.5 * eps * eps) / (3.0 * mu * L)
    return q_side, q_supply


def _areas(case):
    """Wetted areas (m^2): shaft, ring bore, ring outside, housing bore."""
    g = case.frb.geometry
    return (
        2 * math.pi * g.R_shaft * g.L_inner,
        2 * math.pi * g.R_ring_inner * g.L_inner,
        2 * math.pi * g.R_ring_outer * g.L_outer,
        2 * math.pi * g.R_bore * g.L_outer,
    )


def _balance(case, case_t, th, eq, t_inner_c, t_outer_c):
    """The linear energy balance at an operating point: (T_inner, T_outer, T_ring) (C) that close it for
    the powers and flows of ``eq`` (computed at ``case_t``'s viscosities, the oil's at t_inner_c and
    t_outer_c), and its parts."""
    mp, fi, fo, _ = equilibrium.point_mass.pack(case_t)
    w_s = eq.shaft_speed_rpm * params.RPM
    w_r = eq.ring_speed_rpm * params.RPM
    Vi = eq.eps_inner * abs(dispatch.wedge_speed(w_s, w_r, int(fi[dispatch.P_WEDGE])))
    Vo = eq.eps_outer * abs(dispatch.wedge_speed(w_r, 0.0, int(fo[dispatch.P_WEDGE])))
    qi = film_flows(fi, eq.eps_inner, Vi, th.oil_supply_pressure_pa)
    qo = film_flows(fo, eq.eps_outer, Vo, th.oil_supply_pressure_pa)
    rho_cp_i = th.oil.density_at(t_inner_c) * th.oil.cp_j_kgk
    rho_cp_o = th.oil.density_at(t_outer_c) * th.oil.cp_j_kgk
    k = th.hot_oil_carryover
    mix = 2.0 * (1.0 - k) / (1.0 + k)
    Gi, Go = mix * rho_cp_i * sum(qi), mix * rho_cp_o * sum(qo)
    a_s, a_ri, a_ro, a_h = _areas(case)  # the wetted areas of the parts as given (cold)
    hs, hri, hro, hh = th.h_shaft_w_m2k * a_s, th.h_ring_w_m2k * a_ri, th.h_ring_w_m2k * a_ro, th.h_housing_w_m2k * a_h
    Ts, Tsh, Th = th.oil_supply_temperature_c, th.t_shaft_c, th.t_housing_c
    Pi, Po = eq.power_loss_inner_w, eq.power_loss_outer_w
    # unknowns (T_i, T_o, T_r): the inner film, the outer film, the ring
    A = np.array([[Gi + hs + hri, 0.0, -hri], [0.0, Go + hro + hh, -hro], [hri, hro, -(hri + hro)]])
    b = np.array([Pi + Gi * Ts + hs * Tsh, Po + Go * Ts + hh * Th, 0.0])
    if hri + hro == 0.0:  # an insulated ring: its temperature is the films' mean
        A[2] = [0.5, 0.5, -1.0]
    T = np.linalg.solve(A, b)
    parts = dict(qi=qi, qo=qo, Gi=Gi, Go=Go, hs=hs, hri=hri, hro=hro, hh=hh, rho_cp_i=rho_cp_i, rho_cp_o=rho_cp_o)
    return T, parts


def _x0_of(eq, case_t):
    """equilibrium.solve's starting vector from an operating point."""
    clip = lambda e: min(max(e, 1e-6), 1 - 1e-9)
    return np.array(
        [
            equilibrium.logit(clip(eq.eps_inner)),
            math.radians(eq.attitude_inner_deg),
            equilibrium.logit(clip(eq.eps_outer)),
            math.radians(eq.attitude_outer_deg),
            eq.ring_speed_ratio,
        ]
    )


# -------------------------------------------------------------------------------- the solve


def steady_state(case, rpm, guess=None, tables=None, xtol_c=1e-9, thermal=None):
    """The steady thermal operating point of a point-mass FRB ``case`` at ``rpm`` (module docstring).

    Parameters
    ----------
    case : PointMassCase         its mu_inner, mu_outer are replaced by the oil's at the film temperatures
    rpm : float                  shaft speed (RPM), > 0
    guess : ThermalEquilibrium, optional   a nearby solution to start from (a sweep's previous point)
    tables : optional            packed (tmeta, tdata) (default: the case's)
    xtol_c : float               the temperatures' tolerance (K)
    thermal : ThermalModel, optional   the thermal data (default: the case's own, ``case.frb.thermal``)

    Returns
    -------
    ThermalEquilibrium
    """
    if not isinstance(case, params.PointMassCase):
        raise ParameterError(f"case {getattr(case, 'name', case)!r}: the steady thermal state needs a point-mass case (one FRB)")
    th = case.frb.thermal if thermal is None else thermal
    if not isinstance(th, ThermalModel):
        raise ParameterError(
            f"case {case.name!r}: no thermal data (thermal = {th!r}); give the case an oil "
            '(oil = "5W-30", oil_supply_temperature_c = 90) or pass a ThermalModel'
        )
    rpm = check_real("rpm", rpm, unit="RPM", lo=0.0)
    tables = equilibrium.tables_of(case, tables)
    state = {"x0": None if guess is None else _x0_of(guess.mechanics, case)}

    lo, hi = th.oil.pour_point_c, th.oil.t_max_c

    def solve_at(T):
        """The operating point at temperatures T (clipped into the oil's range: an iterate outside it is
        pulled back by the residual; a solution outside it is refused below)."""
        t_i, t_o, t_r = (min(max(float(v), lo), hi) for v in T)
        case_t = case_at(case, th, t_i, t_o, t_r)
        eq = equilibrium.solve(case_t, rpm, x0=state["x0"], tables=tables)
        state["x0"] = _x0_of(eq, case_t)
        return case_t, eq, (t_i, t_o, t_r)

    def residual(T):
        case_t, eq, Tc = solve_at(T)
        T_new, _ = _balance(case, case_t, th, eq, Tc[0], Tc[1])
        return np.asarray(T_new) - np.asarray(T)

    if guess is not None:
        T0 = np.array([guess.temperature_inner_c, guess.temperature_outer_c, guess.temperature_ring_c])
    else:
        T0 = np.full(3, th.oil_supply_temperature_c)
    sol = optimize.root(residual, T0, method="hybr", options={"xtol": 1e-13})
    T = sol.x
    r = residual(T)
    if not np.all(np.isfinite(r)) or np.max(np.abs(r)) > xtol_c:
        T = _fixed_point(residual, T0, xtol_c)
    for where, t in zip(("inner film", "outer film", "ring"), T):
        if not lo <= t <= hi:
            raise equilibrium.EquilibriumError(
                f"case {case.name!r} at {rpm:g} RPM: the {where} would run at {t:.1f} C, outside the oil's range "
                f"[{lo:g}, {hi:g}] C: more oil flow, heat transfer or a cooler supply would be needed"
            )
    case_t, eq, _ = solve_at(T)
    T_new, parts = _balance(case, case_t, th, eq, T[0], T[1])
    err = float(np.max(np.abs(T_new - T)))
    if err > 1e3 * max(xtol_c, 1e-9):
        raise equilibrium.EquilibriumError(
            f"case {case.name!r} at {rpm:g} RPM: the film temperatures did not converge (last change {err:.3g} K)"
        )
    return _report(case, th, rpm, T, case_t, eq, parts)


def _fixed_point(residual, T, xtol, damping=0.5, max_iter=400):
    """Damped fixed-point iteration T <- T + damping * residual(T) (a fallback for the hybrid method)."""
    for _ in range(max_iter):
        r = residual(T)
        T = T + damping * r
        if np.max(np.abs(r)) < xtol:
            break
    return T


def _report(case, th, rpm, T, case_t, eq, parts):
    t_i, t_o, t_r = (float(v) for v in T)
    k = th.hot_oil_carryover
    Ts = th.oil_supply_temperature_c
    # T_f = (T_in + T_out)/2 with T_in = (1 - k) Ts + k T_out  =>  T_out = (2 T_f - (1 - k) Ts) / (1 + k)
    tout_i = (2 * t_i - (1 - k) * Ts) / (1 + k)
    tout_o = (2 * t_o - (1 - k) * Ts) / (1 + k)
    qi, qo = sum(parts["qi"]), sum(parts["qo"])
    to_oil = (1 - k) * (parts["rho_cp_i"] * qi * (tout_i - Ts) + parts["rho_cp_o"] * qo * (tout_o - Ts))
    to_shaft = parts["hs"] * (t_i - th.t_shaft_c)
    to_housing = parts["hh"] * (t_o - th.t_housing_c)
    inner_to_ring = parts["hri"] * (t_i - t_r)
    p = eq.power_loss_inner_w + eq.power_loss_outer_w
    return ThermalEquilibrium(
        shaft_speed_rpm=float(rpm),
        temperature_inner_c=t_i,
        temperature_outer_c=t_o,
        temperature_inner_outlet_c=tout_i,
        temperature_outer_outlet_c=tout_o,
        temperature_ring_c=t_r,
        mu_inner_pa_s=case_t.frb.geometry.mu_inner,
        mu_outer_pa_s=case_t.frb.geometry.mu_outer,
        power_loss_inner_w=eq.power_loss_inner_w,
        power_loss_outer_w=eq.power_loss_outer_w,
        flow_inner_m3_s=qi,
        flow_outer_m3_s=qo,
        flow_inner_supply_pressure_m3_s=parts["qi"][1],
        flow_outer_supply_pressure_m3_s=parts["qo"][1],
        heat_to_oil_w=to_oil,
        heat_to_shaft_w=to_shaft,
        heat_to_housing_w=to_housing,
        heat_inner_to_ring_w=inner_to_ring,
        C_inner_m=case_t.frb.geometry.C_inner,
        C_outer_m=case_t.frb.geometry.C_outer,
        energy_balance_residual_w=p - (to_oil + to_shaft + to_housing),
        ring_speed_ratio=eq.ring_speed_ratio,
        mechanics=eq,
        thermal=th.describe(),
    )


def sweep(case, rpms, tables=None, thermal=None):
    """:func:`steady_state` along increasing speeds ``rpms`` (RPM), each started from the last."""
    rpms = [check_real("rpm", r, unit="RPM", lo=0.0) for r in rpms]
    if any(b <= a for a, b in zip(rpms, rpms[1:])):
        raise ParameterError("rpm sweep: the speeds must increase strictly")
    tables = equilibrium.tables_of(case, tables)
    out, guess = [], None
    for r in rpms:
        guess = steady_state(case, r, guess=guess, tables=tables, thermal=thermal)
        out.append(guess)
    return out


def isothermal_points(case, points):
    """The isothermal operating points at the speeds of ``points`` (steady thermal states of ``case``):
    both films at the oil's viscosity at its supply temperature, no heating (the comparison that shows
    what the thermal films change)."""
    th = case.frb.thermal
    mu_s = th.oil.viscosity(th.oil_supply_temperature_c)
    iso_case = case.with_options(geometry=replace(case.frb.geometry, mu_inner=mu_s, mu_outer=mu_s), thermal=None)
    return [equilibrium.solve(iso_case, p.shaft_speed_rpm) for p in points]


def sweep_record(case, points, isothermal):
    """A thermal sweep as plain JSON values: the case, its thermal data, each point with the isothermal
    ring speed ratio beside it (what ``frbfast equilibrium --rpm-max`` writes as thermal.json)."""
    th = case.frb.thermal
    return {
        "case": case.name,
        "thermal": th.describe(),
        "isothermal_mu_pa_s": th.oil.viscosity(th.oil_supply_temperature_c),
        "points": [dict(p.as_dict(), isothermal_ring_speed_ratio=e.ring_speed_ratio) for p, e in zip(points, isothermal)],
    }
