"""Lubricating oils: viscosity and density against temperature from a data sheet's points.

Kinematic viscosity by the Walther relation of ASTM D341 (the straight line of a viscosity-temperature
chart), fitted through the two points every oil data sheet prints, nu(40 C) and nu(100 C):

    Z(nu) = nu + 0.7 + exp(-1.47 - 1.84 nu - 0.51 nu^2)          (nu in mm^2/s)
    log10 log10 Z = A - B log10 T                                   (T in K)
    nu(Z) = (Z - 0.7) - exp(-0.7487 - 3.295 (Z - 0.7) + 0.6119 (Z - 0.7)^2 - 0.3193 (Z - 0.7)^3)

(the exponential terms are D341's low-viscosity corrections; the two are inverse to 2.4e-4 relative below
3 mm^2/s, 3e-6 from 3 to 5 mm^2/s and exactly above 10 mm^2/s, tests/test_thermal.py).
Density by a linear thermal expansion from the sheet's density at 15 C,

    rho(T) = rho_15 (1 - beta (T - 15 C)),

and the dynamic viscosity mu = rho nu (Pa s). An :class:`Oil` refuses what it cannot stand for: a
viscosity that does not fall with temperature, non-positive values, and temperatures below its pour
point (where the oil no longer flows as a Newtonian liquid) or above ``t_max_c``.

The catalogue :data:`CATALOGUE` holds only oils whose numbers have a named source (see each entry);
any other oil is given by its own two points (:meth:`Oil.from_points`, or a TOML table
``{kv40_mm2s = ..., kv100_mm2s = ..., density_15c_kg_m3 = ...}``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .params import ParameterError, check_real

C_TO_K = 273.15
BETA_DEFAULT = 6.5e-4  # 1/K: volumetric expansion of mineral and synthetic engine oils [A]
CP_DEFAULT = 2000.0  # J/(kg K): specific heat of engine oil near 100 C [A]
POUR_POINT_DEFAULT_C = -30.0  # C: for an oil given by its points without a pour point [A]
T_MAX_DEFAULT_C = 200.0  # C: beyond this the two-point Walther line is extrapolated too far [A]


def walther_z(nu_mm2s):
    """ASTM D341's Z of a kinematic viscosity nu (mm^2/s)."""
    return nu_mm2s + 0.7 + math.exp(-1.47 - 1.84 * nu_mm2s - 0.51 * nu_mm2s * nu_mm2s)


def walther_nu(z):
    """The kinematic viscosity (mm^2/s) of ASTM D341's Z (the inverse of :func:`walther_z`)."""
    a = z - 0.7
    return a - math.exp(-0.7487 - 3.295 * a + 0.6119 * a * a - 0.3193 * a * a * a)


def _loglog(nu_mm2s):
    return math.log10(math.log10(walther_z(nu_mm2s)))


@dataclass(frozen=True)
class Oil:
    """An oil from its data sheet: kinematic viscosity at 40 C and 100 C (mm^2/s), density at 15 C (kg/m^3).

    beta_per_k : volumetric thermal expansion (1/K) of the density line
    cp_j_kgk : specific heat (J/(kg K)), taken constant
    pour_point_c : lowest temperature (C) the oil is used at
    t_max_c : highest temperature (C) the fit is used at
    source : where the numbers come from (printed with every result that uses the oil)
    hths_150c_mpas : the data sheet's high-temperature high-shear viscosity at 150 C (mPa s), if it gives
        one: not used by the model (a shear-thinned value), a check on the low-shear line
    """

    name: str
    kv40_mm2s: float
    kv100_mm2s: float
    density_15c_kg_m3: float
    beta_per_k: float = BETA_DEFAULT
    cp_j_kgk: float = CP_DEFAULT
    pour_point_c: float = POUR_POINT_DEFAULT_C
    t_max_c: float = T_MAX_DEFAULT_C
    source: str = "user's own data"
    hths_150c_mpas: float | None = None

    def __post_init__(self):
        kv40 = check_real(f"oil {self.name!r}: kv40_mm2s", self.kv40_mm2s, unit="mm^2/s", lo=0.0)
        kv100 = check_real(f"oil {self.name!r}: kv100_mm2s", self.kv100_mm2s, unit="mm^2/s", lo=0.0)
        if not kv100 < kv40:
            raise ParameterError(
                f"oil {self.name!r}: kv100_mm2s = {kv100!r} mm^2/s against kv40_mm2s = {kv40!r} mm^2/s: an oil's "
                "viscosity falls with temperature; allowed kv100_mm2s < kv40_mm2s"
            )
        check_real(f"oil {self.name!r}: density_15c_kg_m3", self.density_15c_kg_m3, unit="kg/m^3", lo=500.0, hi=1500.0)
        check_real(f"oil {self.name!r}: beta_per_k", self.beta_per_k, unit="1/K", lo=0.0, hi=2e-3, lo_open=False)
        check_real(f"oil {self.name!r}: cp_j_kgk", self.cp_j_kgk, unit="J/(kg K)", lo=500.0, hi=5000.0)
        check_real(f"oil {self.name!r}: pour_point_c", self.pour_point_c, unit="C", lo=-80.0, hi=39.0)
        check_real(f"oil {self.name!r}: t_max_c", self.t_max_c, unit="C", lo=100.0, hi=300.0, lo_open=False)
        if self.density_at(self.t_max_c) <= 0.0:
            raise ParameterError(
                f"oil {self.name!r}: beta_per_k = {self.beta_per_k!r} 1/K leaves no density at "
                f"t_max_c = {self.t_max_c!r} C; allowed beta_per_k < 1 / (t_max_c - 15 C)"
            )

    @classmethod
    def from_points(cls, kv40_mm2s, kv100_mm2s, density_15c_kg_m3, name="user oil", **kw):
        """An oil given by its own data-sheet points (see the class)."""
        return cls(name, kv40_mm2s, kv100_mm2s, density_15c_kg_m3, **kw)

    # ---------------------------------------------------------------------------------- the line
    @property
    def walther_ab(self):
        """(A, B) of log10 log10 Z = A - B log10 T (T in K) through the two data-sheet points."""
        t1, t2 = math.log10(40.0 + C_TO_K), math.log10(100.0 + C_TO_K)
        z1, z2 = _loglog(self.kv40_mm2s), _loglog(self.kv100_mm2s)
        b = (z1 - z2) / (t2 - t1)
        return z1 + b * t1, b

    def check_temperature(self, t_c, what="temperature"):
        """t_c (C) if the oil stands for it, else a ParameterError naming ``what``."""
        return check_real(f"{what} (oil {self.name!r})", t_c, unit="C", lo=self.pour_point_c, hi=self.t_max_c, lo_open=False)

    def kinematic_viscosity(self, t_c):
        """nu (m^2/s) at t_c (C) from the Walther line (module docstring)."""
        t_c = self.check_temperature(t_c)
        a, b = self.walther_ab
        return walther_nu(10.0 ** (10.0 ** (a - b * math.log10(t_c + C_TO_K)))) * 1e-6

    def density_at(self, t_c):
        """rho (kg/m^3) at t_c (C): rho_15 (1 - beta (t - 15))."""
        return self.density_15c_kg_m3 * (1.0 - self.beta_per_k * (t_c - 15.0))

    def viscosity(self, t_c):
        """Dynamic viscosity mu = rho nu (Pa s) at t_c (C)."""
        return self.density_at(self.check_temperature(t_c)) * self.kinematic_viscosity(t_c)

    def temperature_of_viscosity(self, mu_pa_s):
        """The temperature (C) at which the oil has dynamic viscosity mu (Pa s) (bisection on the
        monotone mu(T)); ParameterError if mu lies outside [mu(t_max_c), mu(pour_point_c)]."""
        lo, hi = self.pour_point_c, self.t_max_c
        mu_hi, mu_lo = self.viscosity(lo), self.viscosity(hi)
        check_real(f"viscosity (oil {self.name!r})", mu_pa_s, unit="Pa s", lo=mu_lo, hi=mu_hi, lo_open=False)
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if self.viscosity(mid) > mu_pa_s:
                lo = mid
            else:
                hi = mid
            if hi - lo < 1e-10:
                break
        return 0.5 * (lo + hi)

    def describe(self):
        return {
            "name": self.name,
            "kv40_mm2s": self.kv40_mm2s,
            "kv100_mm2s": self.kv100_mm2s,
            "density_15c_kg_m3": self.density_15c_kg_m3,
            "beta_per_k": self.beta_per_k,
            "cp_j_kgk": self.cp_j_kgk,
            "pour_point_c": self.pour_point_c,
            "t_max_c": self.t_max_c,
            "source": self.source,
            "hths_150c_mpas": self.hths_150c_mpas,
        }


# The catalogue: only oils whose numbers have a named source; any other oil is given by its points. The
# product pages are those of the oils' maker as mirrored in the GitHub repository khwsab/Documentum
# (ExxonMobil product pages, the file named in each entry). A density given at 15.6 C (60 F) is carried to
# 15 C along the density line (beta 6.5e-4 /K: +0.04 %). The pour point is SAE J300's low-temperature pumping
# limit of the winter grade (0W -40 C, 5W -35 C, 10W -30 C, 15W -25 C) where the page gives none.
# hths_150c_mpas is the page's high-temperature high-shear viscosity at 150 C and 1e6 /s (ASTM D4683): a
# multigrade oil's shear-thinned value, below the low-shear Walther line, kept as a check on the line.
_MOBIL = "khwsab/Documentum (a mirror of ExxonMobil product pages), "


def _at_15c(rho_kg_m3, t_c):
    """A density measured at t_c (C) carried to 15 C along the default density line."""
    return rho_kg_m3 / (1.0 - BETA_DEFAULT * (t_c - 15.0))


CATALOGUE = {
    "0W-20": Oil(
        "0W-20",
        44.8,
        8.7,
        _at_15c(841.0, 15.6),
        pour_point_c=-40.0,
        hths_150c_mpas=2.7,
        source="Mobil 1 0W-20 product page (2015-07-01): 44.8 mm^2/s at 40 C, 8.7 mm^2/s at 100 C, "
        "VI 173, 0.841 g/ml at 15.6 C, HTHS 2.7 mPa s; " + _MOBIL + "AP-English-LCW/carengineoils_au_products_mobil-1-0W-20.aspx",
    ),
    "5W-30": Oil(
        "5W-30",
        61.7,
        11.0,
        _at_15c(855.0, 15.6),
        pour_point_c=-35.0,
        hths_150c_mpas=3.1,
        source="Mobil 1 5W-30 product page (2010-01-01), the thesis's oil: 61.7 mm^2/s at 40 C, "
        "11.0 mm^2/s at 100 C, VI 172, 0.855 g/ml at 15.6 C, HTHS 3.1 mPa s; "
        + _MOBIL
        + "Canada-English-LCW/carengineoils_products_mobil-1_5w30.aspx",
    ),
    "5W-30-thesis": Oil(
        "5W-30-thesis",
        60.0,
        11.0,
        850.0,
        pour_point_c=-35.0,
        source="the thesis's oil (Mobil 1 5W-30) with the thesis's rounded values, as "
        "docs/frb-model.md section 7 gives them: 'about 60 mm^2/s at 40 C, about 11 mm^2/s "
        "at 100 C, density about 850 kg/m^3'; the product page's values are oil 5W-30",
    ),
    "10W-40": Oil(
        "10W-40",
        96.0,
        14.4,
        877.0,
        pour_point_c=-30.0,
        hths_150c_mpas=3.8,
        source="Mobil Super 2000 X2 10W-40 product page (2012-08-01): 96 mm^2/s at 40 C, 14.4 mm^2/s at "
        "100 C, VI 155, 0.877 g/ml at 15 C, HTHS 3.8 mPa s; "
        + _MOBIL
        + "AP-English-LCW/carengineoils_au_products_mobil-super-2000-x2-10w40.aspx",
    ),
    "15W-40": Oil(
        "15W-40",
        110.0,
        14.65,
        876.0,
        pour_point_c=-25.0,
        hths_150c_mpas=4.3,
        source="Mobil Delvac 1300 Super 15W-40 product page (2010-01-01): 110 mm^2/s at 40 C, "
        "14.65 mm^2/s at 100 C, VI 137, 0.876 g/ml at 15 C, HTHS 4.3 mPa s; "
        + _MOBIL
        + "Canada-English-LCW/heavydutyengineoils_products_engine-oils_mobil-delvac-1300-super-"
        "15w40.aspx",
    ),
}

# SAE J300 kinematic viscosity at 100 C (mm^2/s) of each high-temperature grade: [min, max)
J300_KV100 = {
    "8": (4.0, 6.1),
    "12": (5.0, 7.1),
    "16": (6.1, 8.2),
    "20": (6.9, 9.3),
    "30": (9.3, 12.5),
    "40": (12.5, 16.3),
    "50": (16.3, 21.9),
    "60": (21.9, 26.1),
}

OIL_KEYS = (
    "name",
    "kv40_mm2s",
    "kv100_mm2s",
    "density_15c_kg_m3",
    "beta_per_k",
    "cp_j_kgk",
    "pour_point_c",
    "t_max_c",
    "source",
    "hths_150c_mpas",
)


def oil(spec):
    """An :class:`Oil` from a catalogue name (``"5W-30"``), an Oil, or a dict of its keys."""
    if isinstance(spec, Oil):
        return spec
    if isinstance(spec, str):
        if spec not in CATALOGUE:
            raise ParameterError(
                f"oil = {spec!r}: not in the catalogue; allowed {sorted(CATALOGUE)} or a table "
                "{kv40_mm2s = ..., kv100_mm2s = ..., density_15c_kg_m3 = ...}"
            )
        return CATALOGUE[spec]
    if isinstance(spec, dict):
        unknown = sorted(set(spec) - set(OIL_KEYS))
        if unknown:
            raise ParameterError(f"oil: unknown key(s) {unknown}; allowed {list(OIL_KEYS)}")
        missing = [k for k in ("kv40_mm2s", "kv100_mm2s", "density_15c_kg_m3") if k not in spec]
        if missing:
            raise ParameterError(
                f"oil: missing {missing}; an oil needs kv40_mm2s, kv100_mm2s and density_15c_kg_m3 (its data sheet's points)"
            )
        kw = dict(spec)
        return Oil(kw.pop("name", "user oil"), **kw)
    raise ParameterError(f"oil = {spec!r}: expected a catalogue name {sorted(CATALOGUE)} or a table of points")
