"""The thermal data of a floating ring bearing (validated; the physics is :mod:`frbfast.thermal`'s and
:mod:`frbfast.models.point_mass_thermal`'s, docs/frb-model.md section 11).

A point-mass case with an ``oil`` key carries a :class:`ThermalModel`; every field is a case key of the
same name (SI, temperatures in C). Values marked [A] are assumed, each with its reason.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from . import oils, params
from .params import check_real

H_DEFAULT = 1000.0  # W/(m^2 K): film-to-surface heat transfer coefficient [A]
DP_SUPPLY_DEFAULT = 3e5  # Pa: oil feed pressure above the film edges [A] (passenger-car turbochargers: 2-4 bar)


@dataclass(frozen=True)
class ThermalModel:
    """The thermal data of an FRB (module docstring; SI, temperatures in C).

    oil : an :class:`frbfast.oils.Oil`, a catalogue name or a table of its points
    oil_supply_temperature_c : temperature of the oil fed to both films (the parts start at it too)
    oil_supply_pressure_pa : feed pressure above the films' edge pressure (drives the supply-pressure flow)
    shaft_temperature_c, housing_temperature_c : the shaft's and the housing's surface temperatures
        (None: the supply temperature)
    h_shaft_w_m2k, h_ring_w_m2k, h_housing_w_m2k : film-to-surface heat transfer coefficients
    hot_oil_carryover : kappa in [0, 1): the fraction of leaving oil that re-enters the film
    thermal_growth : clearances follow the parts' temperatures (expansion coefficients alpha_*_per_k from
        their cold values at reference_temperature_c)
    c_ring_j_kgk : the ring's specific heat (its heat capacity with the case's m_ring: run-ups only)
    """

    oil: object
    oil_supply_temperature_c: float
    oil_supply_pressure_pa: float = DP_SUPPLY_DEFAULT
    shaft_temperature_c: float | None = None
    housing_temperature_c: float | None = None
    h_shaft_w_m2k: float = H_DEFAULT
    h_ring_w_m2k: float = H_DEFAULT
    h_housing_w_m2k: float = H_DEFAULT
    hot_oil_carryover: float = 0.0
    thermal_growth: bool = False
    alpha_shaft_per_k: float = 11.5e-6  # steel [A]
    alpha_ring_per_k: float = 18.0e-6  # bronze or brass [A]
    alpha_housing_per_k: float = 10.5e-6  # cast iron [A]
    reference_temperature_c: float = 20.0
    c_ring_j_kgk: float = 380.0  # bronze [A]

    def __post_init__(self):
        object.__setattr__(self, "oil", oils.oil(self.oil))
        self.oil.check_temperature(self.oil_supply_temperature_c, "oil_supply_temperature_c")
        check_real("oil_supply_pressure_pa", self.oil_supply_pressure_pa, unit="Pa", lo=0.0, lo_open=False)
        for k in ("shaft_temperature_c", "housing_temperature_c"):
            if getattr(self, k) is not None:
                self.oil.check_temperature(getattr(self, k), k)
        for k in ("h_shaft_w_m2k", "h_ring_w_m2k", "h_housing_w_m2k"):
            check_real(k, getattr(self, k), unit="W/(m^2 K)", lo=0.0, lo_open=False)
        check_real("hot_oil_carryover", self.hot_oil_carryover, lo=0.0, hi=1.0, lo_open=False, hi_open=True)
        params.check_bool("thermal_growth", self.thermal_growth)
        for k in ("alpha_shaft_per_k", "alpha_ring_per_k", "alpha_housing_per_k"):
            check_real(k, getattr(self, k), unit="1/K", lo=0.0, hi=1e-4, lo_open=False)
        check_real("reference_temperature_c", self.reference_temperature_c, unit="C", lo=-50.0, hi=100.0, lo_open=False)
        check_real("c_ring_j_kgk", self.c_ring_j_kgk, unit="J/(kg K)", lo=50.0, hi=5000.0)

    @property
    def t_shaft_c(self):
        return self.oil_supply_temperature_c if self.shaft_temperature_c is None else self.shaft_temperature_c

    @property
    def t_housing_c(self):
        return self.oil_supply_temperature_c if self.housing_temperature_c is None else self.housing_temperature_c

    def describe(self):
        d = asdict(self)
        d["oil"] = self.oil.describe()
        return d

    def case_keys(self):
        """The case keys that rebuild this model (the oil by its catalogue name when it is one)."""
        d = self.describe()
        cat = oils.CATALOGUE.get(self.oil.name)
        d["oil"] = self.oil.name if cat == self.oil else {k: v for k, v in d["oil"].items() if v is not None}
        return {k: v for k, v in d.items() if v is not None}


THERMAL_KEYS = {
    "oil": 'catalogue name ("5W-30") or {kv40_mm2s = ..., kv100_mm2s = ..., density_15c_kg_m3 = ...}: turns the '
    "thermal model on (mu_inner and mu_outer then follow the films' temperatures)",
    "oil_supply_temperature_c": "oil supply temperature (C)",
    "oil_supply_pressure_pa": "oil feed pressure above the film edges (Pa), default 3e5",
    "shaft_temperature_c": "shaft surface temperature (C), default: the supply's",
    "housing_temperature_c": "housing bore temperature (C), default: the supply's",
    "h_shaft_w_m2k": "inner film to shaft heat transfer coefficient (W/(m^2 K))",
    "h_ring_w_m2k": "films to ring heat transfer coefficient (W/(m^2 K))",
    "h_housing_w_m2k": "outer film to housing heat transfer coefficient (W/(m^2 K))",
    "hot_oil_carryover": "fraction of leaving oil that re-enters the film, in [0, 1)",
    "thermal_growth": "clearances follow the parts' temperatures (bool)",
    "alpha_shaft_per_k": "shaft thermal expansion (1/K)",
    "alpha_ring_per_k": "ring thermal expansion (1/K)",
    "alpha_housing_per_k": "housing thermal expansion (1/K)",
    "reference_temperature_c": "temperature (C) at which the clearances are as given",
    "c_ring_j_kgk": "ring specific heat (J/(kg K))",
}


def from_keys(label, raw):
    """The ThermalModel of a case's keys (None without ``oil``); ParameterError for thermal keys without it."""
    given = {k: raw[k] for k in THERMAL_KEYS if k in raw}
    if not given:
        return None
    if "oil" not in given:
        raise params.ParameterError(f'case {label!r}: {sorted(given)} need the oil: give oil = "5W-30" or a table of its points')
    if "oil_supply_temperature_c" not in given:
        raise params.ParameterError(f"case {label!r}: oil = {given['oil']!r} needs oil_supply_temperature_c (C)")
    oil = given.pop("oil")
    temp = given.pop("oil_supply_temperature_c")
    if "thermal_growth" in given:
        given["thermal_growth"] = params.check_bool(f"case {label!r}: thermal_growth", given["thermal_growth"])
    return ThermalModel(oil, temp, **given)
