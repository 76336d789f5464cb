"""Validated parameters (SI units): the film formulation, the bearing (:class:`FRB`), the shaft, the
point-mass case and what the FRBs of a rotor case share (:class:`Shared`); a run's settings and speed
profile are :mod:`frbfast.run_params`' (re-exported). Every value passes a check of :mod:`frbfast.checks`
(re-exported here: ``params.check_real`` ...), which raises :class:`ParameterError` naming the parameter,
the value and the allowed range, before any compiled code runs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

from .checks import ParameterError, check_bool, check_choice, check_real, positive
from .checks import AccuracyWarning, PaceWarning, check_int, is_number, make_directory, read_text, safe_file_name  # noqa: F401 (re-exported)
from .run_params import MAX_PROFILE_S, MAX_SHAFT_SPEED_RPM, METHODS, RPM, SpeedProfile  # noqa: F401 (re-exported)
from .run_params import RunSettings

ATM = 101325.0  # Pa
G_THESIS = 9.81  # m/s^2, the thesis's gravity (its check uses 0.2 * 9.81 N)

WEDGES = ("mean", "thesis")  # film formulation names (their kernel codes: film.packing)
SHEARS = ("cavitated", "full_film")
TORQUES = ("full", "couette")  # film torques with the pressure-gradient shear, or the thesis's
FILM_MODELS = ("short", "finite", "short_flux_continuous")  # short-bearing films, finite-length films (docs
# section 9), or the short films' Swift-Stieber limit (section 8)


def check_film_model(options, film):
    """The finite film is evaluated from its table only, the flux-continuous short film by the
    rectangle rule only: refuse either with another method."""
    if options.film_model == "finite" and film != "table":
        raise ParameterError(
            f"film = {film!r} with film_model = 'finite': the finite-length film is "
            'evaluated from its table; use film = "table" (its reference solver, '
            'frbfast.builders.reynolds, is for checks, not run-ups), or film_model = "short" for '
            "short-bearing films (a rotor case's default is the finite film)"
        )
    if options.film_model == "short_flux_continuous" and film != "rectangle":
        raise ParameterError(
            f"film = {film!r} with film_model = 'short_flux_continuous': the "
            "flux-continuous short film is evaluated by the rectangle rule only; use film = "
            '"rectangle"'
        )
    if options.outer_seal_leakage is not None and film not in ("exact", "rectangle"):
        raise ParameterError(
            f"film = {film!r} with outer_seal_leakage = {options.outer_seal_leakage!r} m^2/(Pa s): "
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
class FRB:
    """One floating ring bearing (a semi-floating one with its ring locked): its geometry with the films'
    viscosities (Pa s), its ring, and its oil's thermal model (a
    :class:`frbfast.thermal_params.ThermalModel`: the films' temperatures as states; None: isothermal
    films at the geometry's viscosities). What a point-mass case has one of and a rotor case one per
    journal; the film formulation, the shaft and the run are the case's."""

    geometry: FRBGeometry
    ring: Ring
    thermal: object = None

    def __post_init__(self):
        if not isinstance(self.geometry, FRBGeometry):
            raise ParameterError(f"geometry = {self.geometry!r}: expected a frbfast.params.FRBGeometry")
        if not isinstance(self.ring, Ring):
            raise ParameterError(f"ring = {self.ring!r}: expected a frbfast.params.Ring")
        if self.thermal is not None and not all(
            hasattr(self.thermal, k) for k in ("oil", "oil_supply_temperature_c", "case_keys")
        ):
            raise ParameterError(
                f"thermal = {self.thermal!r}: expected a frbfast.thermal_params.ThermalModel or None (isothermal)"
            )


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


# -------------------------------------------------------------------------------- the case

FRB_FIELDS = tuple(f.name for f in fields(FRB))  # a bearing's, as a point-mass case's with_options takes them
RUN_SETTINGS = tuple(f.name for f in fields(RunSettings))  # the run's knobs, as case.with_options takes them


def split_changes(case, changes):
    """(the case's run with the changes to it, the other changes): ``case.with_options``'s keyword
    arguments sorted into the run's (:data:`RUN_SETTINGS`) and the case's own."""
    run = {k: v for k, v in changes.items() if k in RUN_SETTINGS}
    rest = {k: v for k, v in changes.items() if k not in RUN_SETTINGS}
    base = rest.pop("run", case.run)  # a whole run given, then its fields changed
    return (replace(base, **run) if run else base), rest


def check_case_options(case):
    """Check what a point-mass case and a rotor case share beside their bearings: the run, the drag
    switch, gravity (m/s^2), the film model against the run's film method, which must evaluate it, and
    the formulation against every FRB's oil (sealed ends carry no heat balance)."""
    if not isinstance(case.run, RunSettings):
        raise ParameterError(f"run = {case.run!r}: expected a frbfast.params.RunSettings")
    if not isinstance(case.options, FilmOptions):
        raise ParameterError(f"options = {case.options!r}: expected a frbfast.params.FilmOptions")
    check_bool("drag", case.drag)
    check_real("gravity", case.gravity, unit="m/s^2", lo=0.0, lo_open=False)
    check_film_model(case.options, case.run.film)
    for frb in case.frbs:
        if frb.thermal is not None and case.options.outer_seal_leakage is not None:
            raise ParameterError(
                f"outer_seal_leakage = {case.options.outer_seal_leakage!r} m^2/(Pa s) with thermal films "
                f"(oil = {frb.thermal.oil.name!r}): the films' heat balance carries the open ends' "
                "side flow only; drop the oil (an isothermal run) or the seal"
            )


def changed(case, changes):
    """``case`` (a :class:`PointMassCase` or :class:`Shared`) with fields changed, each by its name: the
    case's own, its run's (:data:`RUN_SETTINGS`) or its bearing's (:data:`FRB_FIELDS`)."""
    run, rest = split_changes(case, changes)
    frb = {k: rest.pop(k) for k in FRB_FIELDS if k in rest}
    if frb:
        rest["frb"] = replace(rest.get("frb", case.frb), **frb)
    return replace(case, run=run, **rest)


@dataclass(frozen=True)
class Shared:
    """What the FRBs of a rotor case share, as its case file gives them: the FRB keys at its top level
    (``frb``: each FRB entry's own keys override them, :meth:`frbfast.cases.rotor.RotorSpec.frb_records`;
    a finite-element case's one FRB), the run (``run``), the film formulation (``options``), the physics
    switches ``drag`` and ``gravity`` (m/s^2) and the unbalance's run-up term ``unbalance_tangential``.
    The rotor itself (shaft, wheels, unbalance) is the spec's."""

    frb: FRB
    run: RunSettings
    options: FilmOptions = field(default_factory=FilmOptions)
    drag: bool = True
    gravity: float = G_THESIS
    unbalance_tangential: bool = PointMassShaft.unbalance_tangential

    def __post_init__(self):
        if not isinstance(self.frb, FRB):
            raise ParameterError(f"frb = {self.frb!r}: expected a frbfast.params.FRB")
        check_bool("unbalance_tangential", self.unbalance_tangential)
        check_case_options(self)

    @property
    def frbs(self):
        """The FRB keys as the one FRB they describe (what :func:`check_case_options` checks)."""
        return (self.frb,)

    def with_options(self, **changes):
        """The record with fields changed, each by its name: its own, its run's (:data:`RUN_SETTINGS`)
        or its FRB's (:data:`FRB_FIELDS`)."""
        return changed(self, changes)


@dataclass(frozen=True)
class PointMassCase:
    """A point-mass FRB simulation case (docs/frb-model.md section 5): the bearing (``frb``: its geometry,
    ring and oil), the shaft (``shaft``: a point mass at the bearing), the film formulation
    (``options``), the physics switches ``drag`` (the films' traction forces) and ``gravity`` (m/s^2),
    and how it is run (``run``: speed profile, tolerances, output interval, film method).
    """

    name: str
    frb: FRB
    shaft: PointMassShaft
    run: RunSettings
    options: FilmOptions = field(default_factory=FilmOptions)
    drag: bool = Shared.drag
    gravity: float = Shared.gravity

    def __post_init__(self):
        if not isinstance(self.frb, FRB):
            raise ParameterError(f"frb = {self.frb!r}: expected a frbfast.params.FRB")
        check_case_options(self)

    @property
    def frbs(self):
        """The case's FRBs, one (a rotor case's: one per journal)."""
        return (self.frb,)

    @property
    def unbalance_tangential(self):
        """The unbalance's run-up term switch (its shaft's, :class:`PointMassShaft`)."""
        return self.shaft.unbalance_tangential

    def with_options(self, **changes):
        """The case with fields changed, each by its name: its own (``drag``, ``options``, ...), its
        run's (:data:`RUN_SETTINGS`: ``rtol``, ``film``, ...) or its bearing's (:data:`FRB_FIELDS`:
        ``geometry``, ``ring``, ``thermal``)."""
        return changed(self, changes)

    def describe(self):
        """The formulation recorded with every output."""
        d = self.options.describe()
        d.update(
            case=self.name,
            ring_rotation=self.frb.ring.ring_rotation,
            drag=self.drag,
            gravity_m_s2=self.gravity,
            unbalance_tangential=self.shaft.unbalance_tangential,
            film=self.run.film,
            thermal=None if self.frb.thermal is None else self.frb.thermal.describe(),
        )
        if self.run.film == "rectangle":
            d["rectangle_points"] = self.run.rectangle_points
        return d
