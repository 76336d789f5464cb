"""The thermal block of a floating ring bearing's parameters (docs/frb-model.md section 11): one FRB's oil
(Walther's viscosity law, density, heat capacity), its supply and wall temperatures, the feed of the films'
flows, the conductances and heat capacities, the thermal growth of the clearances, packed after a model's
mechanical parameters; and the timescales and tolerance of the temperature states. Both thermal models
(:mod:`frbfast.models.point_mass_thermal`, :mod:`frbfast.models.rotor_frb_thermal`) carry one block per FRB.
"""

import math

import numpy as np
from numba import njit

from ..oils import C_TO_K

# the thermal block, after the point mass's parameters (its offset: thermal_offset(p))
(
    TH_A,
    TH_B,
    TH_RHO15,
    TH_BETA,
    TH_CP,
    TH_TSUP,
    TH_TSHAFT,
    TH_THOUS,
    TH_DPS,
    TH_KAPPA,
    TH_HAS,
    TH_HARI,
    TH_HARO,
    TH_HAH,
    TH_CRING,
    TH_GROWTH,
    TH_CI_SLOPE,
    TH_CI_OFF,
    TH_CO_SLOPE,
    TH_CO_OFF,
    TH_TREF,
    TH_TMAX,
) = range(22)
N_TH = 22
LN10 = math.log(10.0)

ATOL_TEMPERATURE_K = 1e-4  # the temperature states' absolute tolerance (the case's atol is in m)
H_SLOW_S = 1e-4  # s: the longest steps the mechanics take (the point mass's run-ups: 1e-5 to 1e-4 s)
SLOW_LIMIT = 0.5  # the temperatures are slow states while H_SLOW_S times their couplings' rate stays below


def thermal_coupling_rate(frb):
    """The largest rate (1/s) at which the temperatures drive each other: h A / C between each film and
    the ring, in both directions (their own rates, (G + sum h A) / C, are taken exactly by the
    integrator's diagonal correction of slow states, however stiff; the loads' dependence on them is
    weak: a few percent per kelvin of forces that change over the orbit's period)."""
    th, g = frb.thermal, frb.geometry
    tb = pack(frb)  # the ring's conductances and heat capacity, as the run has them
    h_ri, h_ro = tb[TH_HARI], tb[TH_HARO]
    rho_cp = th.oil.density_at(th.oil.t_max_c) * th.oil.cp_j_kgk  # the lightest oil: the smallest C
    c_i = rho_cp * 2 * math.pi * (g.R_shaft + 0.5 * g.C_inner) * g.L_inner * g.C_inner
    c_o = rho_cp * 2 * math.pi * (g.R_ring_outer + 0.5 * g.C_outer) * g.L_outer * g.C_outer
    return max(h_ri / c_i, h_ro / c_o, (h_ri + h_ro) / tb[TH_CRING])


def temperatures_are_slow(frb):
    """True where the temperatures may be left out of full Newton's coupled system: H_SLOW_S times
    :func:`thermal_coupling_rate` below SLOW_LIMIT."""
    return H_SLOW_S * thermal_coupling_rate(frb) < SLOW_LIMIT


def pack(frb):
    """The thermal block (N_TH, :data:`TH_A` ...) of an FRB (a :class:`frbfast.params.FRB` with an oil): its
    oil, temperatures, flows' feed, conductances and heat capacities, thermal growth (one FRB's data, for any
    model with thermal films)."""
    th = frb.thermal
    g = frb.geometry
    oil = th.oil
    a, b = oil.walther_ab
    tb = np.zeros(N_TH)
    tb[TH_A], tb[TH_B], tb[TH_RHO15], tb[TH_BETA], tb[TH_CP] = a, b, oil.density_15c_kg_m3, oil.beta_per_k, oil.cp_j_kgk
    tb[TH_TSUP], tb[TH_TSHAFT], tb[TH_THOUS] = th.oil_supply_temperature_c, th.t_shaft_c, th.t_housing_c
    tb[TH_DPS], tb[TH_KAPPA] = th.oil_supply_pressure_pa, th.hot_oil_carryover
    tb[TH_HAS] = th.h_shaft_w_m2k * 2 * math.pi * g.R_shaft * g.L_inner
    tb[TH_HARI] = th.h_ring_w_m2k * 2 * math.pi * g.R_ring_inner * g.L_inner
    tb[TH_HARO] = th.h_ring_w_m2k * 2 * math.pi * g.R_ring_outer * g.L_outer
    tb[TH_HAH] = th.h_housing_w_m2k * 2 * math.pi * g.R_bore * g.L_outer
    tb[TH_CRING] = frb.ring.m_ring * th.c_ring_j_kgk
    tb[TH_GROWTH] = 1.0 if th.thermal_growth else 0.0
    tref = th.reference_temperature_c
    tb[TH_CI_SLOPE] = th.alpha_ring_per_k * g.R_ring_inner
    tb[TH_CI_OFF] = -th.alpha_shaft_per_k * g.R_shaft * (th.t_shaft_c - tref)
    tb[TH_CO_SLOPE] = -th.alpha_ring_per_k * g.R_ring_outer
    tb[TH_CO_OFF] = th.alpha_housing_per_k * g.R_bore * (th.t_housing_c - tref)
    tb[TH_TREF], tb[TH_TMAX] = tref, oil.t_max_c
    return tb


@njit(cache=True, fastmath=False, inline="always")
def oil_viscosity(p, o, t_c):
    """(mu (Pa s), d ln mu / dT (1/K)) of the packed oil at t_c (C): ASTM D341's Walther line and the
    linear density (frbfast.oils); the derivative leaves out D341's low-viscosity term (Jacobian only)."""
    tk = t_c + C_TO_K
    u = p[o + TH_A] - p[o + TH_B] * math.log10(tk)
    pu = math.exp(LN10 * u)  # 10^u (exp is cheaper than pow)
    z = math.exp(LN10 * pu)
    a = z - 0.7
    nu = a - math.exp(-0.7487 - 3.295 * a + 0.6119 * a * a - 0.3193 * a * a * a)
    dens = 1.0 - p[o + TH_BETA] * (t_c - 15.0)
    mu = p[o + TH_RHO15] * dens * nu * 1e-6
    dlnz = -LN10 * pu * p[o + TH_B] / tk
    return mu, z * dlnz / nu - p[o + TH_BETA] / dens
