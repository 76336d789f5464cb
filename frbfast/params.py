"""Validated parameters (SI units): the film formulation, the bearing, the shaft, the speed profile, a run's
settings and the point-mass case. Every value passes a check of :mod:`frbfast.checks` (re-exported here:
``params.check_real`` ...), which raises :class:`ParameterError` naming the parameter, the value and the
allowed range, before any compiled code runs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

import numpy as np

from .checks import ParameterError, check_bool, check_choice, check_int, check_real, positive
from .checks import AccuracyWarning, PaceWarning, is_number, make_directory, read_text, safe_file_name  # noqa: F401 (re-exported)

RPM = 2.0 * math.pi / 60.0  # rad/s per RPM
ATM = 101325.0  # Pa
G_THESIS = 9.81  # m/s^2, the thesis's gravity (its check uses 0.2 * 9.81 N)

WEDGES = ("mean", "thesis")  # film formulation names (their kernel codes: film.packing)
SHEARS = ("cavitated", "full_film")
METHODS = ("exact", "table", "rectangle")
TORQUES = ("full", "couette")  # film torques with the pressure-gradient shear, or the thesis's
FILM_MODELS = ("short", "finite", "short_flux_continuous")  # short-bearing films, finite-length films (docs
# section 9), or the short films' Swift-Stieber limit (section 8)


def check_film_model(options, film_method):
    """The finite film is evaluated from its table only, the flux-continuous short film by the
    rectangle rule only: refuse either with another method."""
    if options.film_model == "finite" and film_method != "table":
        raise ParameterError(
            f"film = {film_method!r} with film_model = 'finite': the finite-length film is "
            'evaluated from its table; use film = "table" (its reference solver, '
            'frbfast.builders.reynolds, is for checks, not run-ups), or film_model = "short" for '
            "short-bearing films (a rotor case's default is the finite film)"
        )
    if options.film_model == "short_flux_continuous" and film_method != "rectangle":
        raise ParameterError(
            f"film = {film_method!r} with film_model = 'short_flux_continuous': the "
            "flux-continuous short film is evaluated by the rectangle rule only; use film = "
            '"rectangle"'
        )
    if options.outer_seal_leakage is not None and film_method not in ("exact", "rectangle"):
        raise ParameterError(
            f"film = {film_method!r} with outer_seal_leakage = {options.outer_seal_leakage!r} m^2/(Pa s): "
            "the film tables carry open ends only; a film with sealed ends is evaluated by film = "
            '"exact" (or "rectangle")'
        )


@dataclass(frozen=True)
class FilmOptions:
    """Formulation of both films.

    wedge : "mean" (physical: wbar = (w_inner + w_outer)/2) or "thesis" ((w_inner - w_outer)/2, eq. 2.3)
    shear : "cavitated" (no shear where cavitated) or "full_film" (Petroff over the whole film)
    edge_pressure : Pa absolute, at the film edges z = +-L/2 (ambient or supply)
    torque : "full" (physical: the shear torques with their pressure-gradient (Poiseuille) part, whose
        sum over the two surfaces is the load couple -e F_t: docs/frb-model.md section 4) or "couette"
        (the thesis's: the Couette shear only, so the two torques differ by (r_out / r_in)^2 only)
    film_model : "short" (the short-bearing film, the thesis's), "finite" (the finite-length film at the
        film's own L/D, from the finite table: docs/frb-model.md section 9; needs film method "table") or
        "short_flux_continuous" (the short film whose axial profile meets the cavitation margin with zero
        slope, the limit L/D -> 0 of the Swift-Stieber film: section 8; needs film method "rectangle")
    outer_seal_leakage : None (open ends, default) or the leakage c_s (m^2/(Pa s)) of end seals on the outer
        film: per metre of circumference the flow c_s (p - p_a) passes each seal (the sealed squeeze-film damper
        of docs/frb-model.md section 12; short films, film method "exact" or "rectangle")
    cavitation_margin : dp_c (Pa): how far below the edge pressure the film may go before it
        cavitates (edge pressure minus cavitation pressure); its dimensionless form in a film is
        lambda = dp_c / P0 (docs/frb-model.md section 3). The default, one atmosphere, puts the
        cavitation at 0 Pa absolute under an edge at 1 atm; 0 is the thesis's literal "negative
        gauge pressure -> 0" rule (:attr:`literal_thesis_rule`).

    The one knob of the cavitation model is dp_c: every layer (case keys, the film's parameter
    vector, the kernels' lambda) carries it as it was given, never rebuilt from two pressures.
    """

    wedge: str = "mean"
    shear: str = "cavitated"
    edge_pressure: float = ATM
    cavitation_margin: float = ATM
    film_model: str = "short"
    torque: str = "full"
    outer_seal_leakage: float | None = None

    def __post_init__(self):
        check_choice("wedge", self.wedge, WEDGES)
        check_choice("shear", self.shear, SHEARS)
        check_choice("film_model", self.film_model, FILM_MODELS)
        check_choice("torque", self.torque, TORQUES)
        pa = check_real("edge_pressure", self.edge_pressure, unit="Pa", lo=0.0, lo_open=False)
        dpc = check_real("cavitation_margin", self.cavitation_margin, unit="Pa", lo=0.0, lo_open=False)
        if dpc > pa:
            raise ParameterError(
                f"cavitation_margin = {dpc!r} Pa exceeds edge_pressure = {pa!r} Pa: the film would "
                f"cavitate at {pa - dpc:g} Pa absolute; give cavitation_margin <= edge_pressure "
                "(0 for the thesis's rule, edge_pressure for cavitation at 0 Pa absolute)"
            )
        if self.outer_seal_leakage is not None:
            positive("outer_seal_leakage", self.outer_seal_leakage, "m^2/(Pa s)")
            if self.film_model != "short":
                raise ParameterError(
                    f"outer_seal_leakage = {self.outer_seal_leakage!r} m^2/(Pa s) with film_model = "
                    f'{self.film_model!r}: sealed ends are a short film\'s (film_model = "short")'
                )

    @classmethod
    def literal_thesis(cls, wedge="thesis", shear="cavitated"):
        """The thesis's text read literally: cavitation at the edge (gauge 0) pressure, dp_c = 0."""
        return cls(wedge=wedge, shear=shear, edge_pressure=ATM, cavitation_margin=0.0)

    @property
    def literal_thesis_rule(self):
        """True for dp_c = 0, the thesis's literal rule (the shear then jumps where V reverses)."""
        return self.cavitation_margin == 0.0

    @property
    def cavitation_pressure(self):
        """The absolute pressure (Pa) at which the film cavitates: edge pressure - dp_c."""
        return self.edge_pressure - self.cavitation_margin

    def describe(self):
        """The formulation as a plain dict (recorded with every output)."""
        return {
            "wedge": self.wedge,
            "shear": self.shear,
            "edge_pressure_pa": self.edge_pressure,
            "cavitation_margin_pa": self.cavitation_margin,
            "cavitation_pressure_pa": self.cavitation_pressure,
            "cavitation_rule": "literal_thesis" if self.literal_thesis_rule else "margin",
            "film_model": self.film_model,
            "torque": self.torque,
            "outer_ends": "open" if self.outer_seal_leakage is None else "sealed",
            "outer_seal_leakage_m2_per_pa_s": self.outer_seal_leakage,
        }


# ---------------------------------------------------------------------------- the bearing

MIN_CLEARANCE_M = 5e-7  # a film thinner than the finest ground journals' roughness (Ra 0.1-0.4 um) is no film


@dataclass(frozen=True)
class FRBGeometry:
    """A floating ring bearing: shaft journal, ring and housing (m) and the two oils (Pa s).

    R_ring_inner = R_shaft + C_inner and R_bore = R_ring_outer + C_outer.
    """

    R_shaft: float
    R_ring_outer: float
    C_inner: float
    C_outer: float
    L_inner: float
    L_outer: float
    mu_inner: float
    mu_outer: float

    def __post_init__(self):
        for f in fields(self):
            unit = "Pa s" if f.name.startswith("mu") else "m"
            positive(f.name, getattr(self, f.name), unit)
        if self.R_ring_inner >= self.R_ring_outer:
            raise ParameterError(
                f"R_ring_outer = {self.R_ring_outer!r} m: the ring must be thicker than nothing; "
                f"allowed > R_ring_inner = R_shaft + C_inner = {self.R_ring_inner:g} m"
            )
        for c, r in (("C_inner", self.R_shaft), ("C_outer", self.R_ring_outer)):
            if getattr(self, c) < MIN_CLEARANCE_M:
                raise ParameterError(
                    f"{c} = {getattr(self, c)!r} m: below {MIN_CLEARANCE_M:g} m the oil film is "
                    "thinner than the surfaces' roughness and the film model does not hold; "
                    f"allowed >= {MIN_CLEARANCE_M:g} m (bearing clearances are 5-50 um)"
                )
            if getattr(self, c) > 0.05 * r:
                raise ParameterError(
                    f"{c} = {getattr(self, c)!r} m: must be much smaller than the radius "
                    f"it sits on; allowed <= {0.05 * r:g} m (5 %)"
                )

    @property
    def R_ring_inner(self):
        return self.R_shaft + self.C_inner

    @property
    def R_bore(self):
        return self.R_ring_outer + self.C_outer


RING_ROTATIONS = ("floating", "locked")


@dataclass(frozen=True)
class Ring:
    """The ring: mass (kg), polar moment of inertia (kg m^2) and how it may turn.

    ``ring_rotation`` "floating" (a floating ring bearing: the ring spins, driven by its two films'
    torques) or "locked" (a semi-floating ring bearing: an anti-rotation pin holds the ring's spin at
    zero while it moves freely in its plane; the outer film is then a squeeze-film damper, neither
    surface turning, and the inner film a plain journal bearing turning against a still ring; the
    pin carries the films' torque on the ring).
    """

    m_ring: float
    I_ring: float
    ring_rotation: str = "floating"

    def __post_init__(self):
        positive("m_ring", self.m_ring, "kg")
        positive("I_ring", self.I_ring, "kg m^2")
        check_choice("ring_rotation", self.ring_rotation, RING_ROTATIONS)

    @property
    def locked(self):
        """True for a ring held against rotation (a semi-floating ring bearing)."""
        return self.ring_rotation == "locked"

    @property
    def spin_inertia(self):
        """The inertia (kg m^2) of the ring's spin equation I w_r' = T_r: I_ring for a floating ring,
        infinite for a locked one (T_r / inf = 0 exactly: its spin w_r stays 0.0 bit for bit, and
        the Jacobian's spin row is exactly zero)."""
        return math.inf if self.locked else self.I_ring


@dataclass(frozen=True)
class PointMassShaft:
    """The shaft as a point mass at the bearing (kg) with its unbalance m r (kg m).

    unbalance_tangential adds the run-up term -(m r) w_s' (-sin beta, cos beta).
    """

    m_shaft: float
    unbalance_kgm: float = 0.0
    unbalance_tangential: bool = True

    def __post_init__(self):
        positive("m_shaft", self.m_shaft, "kg")
        check_real("unbalance_kgm", self.unbalance_kgm, unit="kg m", lo=0.0, lo_open=False)


# --------------------------------------------------------------------------- speed profile

MAX_SHAFT_SPEED_RPM = 1.0e6  # a shaft speed above any bearing's (turbochargers: up to about 350,000 RPM)
MAX_PROFILE_S = 3600.0  # simulated time a speed profile may last (s)


@dataclass(frozen=True)
class SpeedProfile:
    """Prescribed shaft speed: piecewise linear in time through (t_s, w_rad_s) knots.

    Held constant after the last knot. ``angle(t)`` is beta = integral of w dt, beta(0) = 0.
    Build with :meth:`constant`, :meth:`linear` or :meth:`table`.
    """

    t_s: tuple
    w_rad_s: tuple

    def __post_init__(self):
        t = np.asarray(self.t_s, float)
        w = np.asarray(self.w_rad_s, float)
        if t.ndim != 1 or t.size < 1 or t.size != w.size:
            raise ParameterError(f"speed profile: need equal-length time and speed lists, got {t.size} and {w.size}")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(w))):
            raise ParameterError("speed profile: times and speeds must be finite numbers")
        if t[0] != 0.0:
            raise ParameterError(f"speed profile: first time = {t[0]!r} s: must be 0")
        if np.any(np.diff(t) <= 0):
            raise ParameterError("speed profile: times must increase strictly")
        if np.any(w < 0):
            raise ParameterError(f"speed profile: speed = {w.min() / RPM:g} RPM ({w.min()!r} rad/s): allowed >= 0")
        if np.any(w > MAX_SHAFT_SPEED_RPM * RPM):
            raise ParameterError(
                f"speed profile: speed = {w.max() / RPM:,.0f} RPM: allowed <= "
                f"{MAX_SHAFT_SPEED_RPM:,.0f} RPM (the fastest turbochargers turn about 350,000 RPM)"
            )
        if t[-1] > MAX_PROFILE_S:
            raise ParameterError(
                f"speed profile: it lasts {t[-1]:,.6g} s (simulated); allowed <= {MAX_PROFILE_S:g} s "
                "(a run-up takes seconds; a slower rate or a longer plateau: split the run)"
            )

    @classmethod
    def constant(cls, w_rad_s):
        return cls((0.0,), (check_real("shaft speed", w_rad_s, unit="rad/s", lo=0.0, lo_open=False),))

    @classmethod
    def linear(cls, w_start_rad_s, w_end_rad_s, accel_rad_s2):
        """Run-up w = w_start + w' t until w_end [2.15]."""
        w0 = check_real("start speed", w_start_rad_s, unit="rad/s", lo=0.0, lo_open=False)
        w1 = check_real("end speed", w_end_rad_s, unit="rad/s", lo=w0)
        a = check_real("run_up_rpm_per_s", accel_rad_s2, unit="rad/s^2", lo=0.0)
        return cls((0.0, (w1 - w0) / a), (w0, w1))

    @classmethod
    def table(cls, t_s, rpm):
        """User table of (t in s, shaft speed in RPM)."""
        return cls(tuple(float(x) for x in t_s), tuple(float(x) * RPM for x in rpm))

    @property
    def t_end(self):
        """Time of the last knot (s)."""
        return float(self.t_s[-1])

    def packed(self):
        """(3, n) array: knot times, speeds, and the angle beta at each knot."""
        t = np.asarray(self.t_s, float)
        w = np.asarray(self.w_rad_s, float)
        beta = np.zeros_like(t)
        beta[1:] = np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))
        return np.vstack([t, w, beta])


# -------------------------------------------------------------------------------- the case


@dataclass(frozen=True)
class RunSettings:
    """How a run-up is run, whatever its bearing and rotor: the speed profile, the simulated time, the
    integrator's tolerances, the output interval and the film method. One record for every kind of case
    (a point-mass case's, a rotor case's), its defaults written here once (the case keys' defaults).

    speed : SpeedProfile        the prescribed shaft speed
    t_end : float or None       simulated time (s); None: the end of the speed profile
    rtol : float                the integrator's relative tolerance (1e-13 .. 0.1)
    atol : float                its absolute tolerance (m; a thermal model's temperatures have their own)
    output_dt : float           output interval (s)
    film_method : str           how the films are evaluated: "table", "exact" or "rectangle" (METHODS)
    rectangle_points : int      samples of the rectangle rule around each film (film_method "rectangle")
    """

    speed: SpeedProfile
    t_end: float | None = None
    rtol: float = 1e-3
    atol: float = 1e-10
    output_dt: float = 1e-5
    film_method: str = "table"
    rectangle_points: int = 100

    def __post_init__(self):
        if not isinstance(self.speed, SpeedProfile):
            raise ParameterError(f"speed = {self.speed!r}: expected a frbfast.params.SpeedProfile")
        if self.t_end is not None:
            positive("t_end", self.t_end, "s")
        check_real("rtol", self.rtol, lo=1e-13, hi=0.1, lo_open=False)
        positive("atol", self.atol, "m")
        positive("output_dt", self.output_dt, "s")
        check_choice("film", self.film_method, METHODS)
        check_int("rectangle_points", self.rectangle_points, lo=3, hi=100_000)  # more adds nothing but time

    @property
    def duration(self):
        """Simulated time (s): t_end if given, else the end of the speed profile."""
        return self.t_end if self.t_end is not None else self.speed.t_end


RUN_SETTINGS = tuple(f.name for f in fields(RunSettings))  # the run's knobs, as case.with_options takes them


def split_changes(case, changes):
    """(the case's run with the changes to it, the other changes): ``case.with_options``'s keyword
    arguments sorted into the run's (:data:`RUN_SETTINGS`) and the case's own."""
    run = {k: v for k, v in changes.items() if k in RUN_SETTINGS}
    rest = {k: v for k, v in changes.items() if k not in RUN_SETTINGS}
    base = rest.pop("run", case.run)  # a whole run given, then its fields changed
    return (replace(base, **run) if run else base), rest


def check_case_options(case):
    """Check what a point-mass case and a rotor case share beside their run (each names its own defaults
    once: the point-mass case's fields; a rotor case takes its first FRB case's): the drag switch, gravity
    (m/s^2), and the film model against the run's film method, which must evaluate it."""
    if not isinstance(case.run, RunSettings):
        raise ParameterError(f"run = {case.run!r}: expected a frbfast.params.RunSettings")
    check_bool("drag", case.drag)
    check_real("gravity", case.gravity, unit="m/s^2", lo=0.0, lo_open=False)
    check_film_model(case.options, case.run.film_method)


@dataclass(frozen=True)
class PointMassCase:
    """A point-mass FRB simulation case (docs/frb-model.md section 5): the bearing (``geometry``, ``ring``,
    the film formulation ``options``, the oil's ``thermal`` model or None for isothermal films), the shaft
    (``shaft``: a point mass at the bearing), the physics switches ``drag`` (the films' traction forces)
    and ``gravity`` (m/s^2), and how it is run (``run``: speed profile, tolerances, output interval, film
    method).
    """

    name: str
    geometry: FRBGeometry
    ring: Ring
    shaft: PointMassShaft
    run: RunSettings
    options: FilmOptions = field(default_factory=FilmOptions)
    drag: bool = True
    gravity: float = G_THESIS
    thermal: object = None  # a frbfast.thermal_params.ThermalModel: the films' temperatures as states

    def __post_init__(self):
        if self.thermal is not None and not all(
            hasattr(self.thermal, k) for k in ("oil", "oil_supply_temperature_c", "case_keys")
        ):
            raise ParameterError(
                f"thermal = {self.thermal!r}: expected a frbfast.thermal_params.ThermalModel or None (isothermal)"
            )
        check_case_options(self)
        if self.thermal is not None and self.options.outer_seal_leakage is not None:
            raise ParameterError(
                f"outer_seal_leakage = {self.options.outer_seal_leakage!r} m^2/(Pa s) with thermal films "
                f"(oil = {self.thermal.oil.name!r}): the films' heat balance carries the open ends' "
                "side flow only; drop the oil (an isothermal run) or the seal"
            )

    def with_options(self, **changes):
        """The case with fields changed: its own (``drag``, ``options``, ...) or its run's
        (:data:`RUN_SETTINGS`: ``rtol``, ``film_method``, ...), each by its name."""
        run, rest = split_changes(self, changes)
        return replace(self, run=run, **rest)

    def describe(self):
        """The formulation recorded with every output."""
        d = self.options.describe()
        d.update(
            case=self.name,
            ring_rotation=self.ring.ring_rotation,
            drag=self.drag,
            gravity_m_s2=self.gravity,
            unbalance_tangential=self.shaft.unbalance_tangential,
            film=self.run.film_method,
            thermal=None if self.thermal is None else self.thermal.describe(),
        )
        if self.run.film_method == "rectangle":
            d["rectangle_points"] = self.run.rectangle_points
        return d
