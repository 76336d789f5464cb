"""Point-mass cases: the keys of one FRB on a point-mass shaft, validated into a
:class:`frbfast.params.PointMassCase` (its FRB, shaft and run records), and back. A rotor case reads its
shared keys (:class:`frbfast.params.Shared`) and each FRB entry through here too (:mod:`frbfast.cases.rotor`)."""

from __future__ import annotations

import difflib
import math

from .. import params, thermal_params

THESIS_RUN_UP_RPM_PER_S = 25000.0  # thesis eq. 2.15 default
SPEED_KEYS = ("shaft_speed_hz", "shaft_speed_rpm", "speed_table", "speed_profile_rad_s")

# key -> description (the allowed keys of a point-mass case)
POINT_MASS_KEYS = {
    "description": "free text",
    "base": "bundled case to start from",
    "shaft_speed_hz": "constant speed, or [start, end] of a linear run-up (Hz)",
    "shaft_speed_rpm": "constant speed, or [start, end] of a linear run-up (RPM)",
    "run_up_rpm_per_s": "run-up rate (RPM/s), default 25000",
    "speed_table": "user profile [[t_s, rpm], ...], piecewise linear",
    "speed_profile_rad_s": "user profile [[t_s, w_rad_s], ...], piecewise linear (SI; what run stores record)",
    "unbalance_kgm": "unbalance m r (kg m)",
    "unbalance_tangential": "include the run-up term (m r) w_s' (bool)",
    "m_shaft": "shaft mass at the bearing (kg)",
    "m_ring": "ring mass (kg)",
    "I_ring": "ring polar moment of inertia (kg m^2)",
    "ring_rotation": '"floating" (a floating ring bearing, default) or "locked" (a semi-floating ring bearing: '
    "the ring held against rotation by a pin, its outer film a squeeze-film damper)",
    "L_inner": "inner film length (m)",
    "L_outer": "outer film length (m)",
    "C_inner": "inner radial clearance (m)",
    "C_outer": "outer radial clearance (m)",
    "R_shaft": "journal radius (m)",
    "R_ring_outer": "ring outer radius (m)",
    "mu_inner": "inner oil viscosity (Pa s)",
    "mu_outer": "outer oil viscosity (Pa s)",
    "t_end": "simulated time (s)",
    "rtol": "relative tolerance",
    "atol": "absolute tolerance (m)",
    "output_dt": "output interval (s)",
    "wedge": '"mean" or "thesis"',
    "shear": '"cavitated" or "full_film"',
    "edge_pressure": "film edge pressure (Pa abs)",
    "outer_seal_leakage": "end seals on the outer film (a sealed squeeze-film damper): their leakage c_s "
    "(m^2/(Pa s)), the flow per metre of circumference and pascal across a seal; unset: open "
    'ends (default); needs film = "exact" or "rectangle"',
    "cavitation_margin": "dp_c (Pa): edge pressure minus cavitation pressure; default 101325; 0 = the thesis's literal rule",
    "drag": "include the film drag forces (bool)",
    "gravity": "gravity (m/s^2)",
    "film": '"table", "exact" or "rectangle"; default "table" ("exact" for a case with outer_seal_leakage: the '
    "tables carry open ends only)",
    "rectangle_points": 'samples of the rectangle rule around each film (film = "rectangle"; default 100)',
    "torque": '"full" (with the pressure-gradient shear, physical; default) or "couette" (the thesis\'s)',
    "film_model": '"short" (short-bearing films, the thesis\'s), "finite" (finite-length films at each film\'s '
    'L/D, from the finite table; needs film = "table") or "short_flux_continuous" (short films with '
    'the Swift-Stieber profile across the width; needs film = "rectangle"); default "finite" for a '
    'rotor case with open ends, else "short"',
}
NOT_USED = {
    "m_shaft": "a rotor's or finite-element shaft's mass comes from its elements and disks",
    "unbalance_kgm": "a rotor's unbalance is given per disk or node",
    "element_groups": "frbfast meshes a shaft itself, from its segments (and bearing_node); the thesis's "
    "element groups (its table 4.5) are quoted in the bundled thesis.toml, and "
    "docs/rotors.md gives the mesh they led to",
}


def check_keys(label, raw, allowed):
    """Refuse a key not in ``allowed``, naming the nearest allowed one (or why a known key is not used here)."""
    for key in raw:
        if key not in allowed and key in NOT_USED:
            raise params.ParameterError(f"case {label!r}: {key} is not used by this kind of case ({NOT_USED[key]})")
        if key not in allowed:
            same = [k for k in allowed if k.lower() == str(key).lower()]
            near = same or difflib.get_close_matches(key, list(allowed), n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise params.ParameterError(f"case {label!r}: unknown key {key!r}{hint}; allowed keys: {', '.join(sorted(allowed))}")


def build(label, raw):
    """The point-mass case of a flat dict of case keys (its own and the thermal films' keys allowed)."""
    check_keys(label, raw, dict(POINT_MASS_KEYS, **thermal_params.THERMAL_KEYS))
    return from_keys(label, raw)


def need(label, raw, key):
    if key not in raw:
        raise params.ParameterError(f"case {label!r}: missing key {key!r} ({POINT_MASS_KEYS.get(key, '')})")
    return raw[key]


def _speed(label, raw):
    has = [k for k in SPEED_KEYS if k in raw]
    if len(has) != 1:
        raise params.ParameterError(f"case {label!r}: give exactly one of {', '.join(SPEED_KEYS)} (got {has or 'none'})")
    key = has[0]
    v = raw[key]
    if key == "speed_profile_rad_s":
        if not isinstance(v, (list, tuple)) or not all(isinstance(r, (list, tuple)) and len(r) == 2 for r in v):
            raise params.ParameterError(f"case {label!r}: speed_profile_rad_s = {v!r}: expected [[t_s, w_rad_s], ...]")
        t = tuple(
            params.check_real(f"speed_profile_rad_s[{i}] time", r[0], unit="s")
            if i
            else params.check_real("speed_profile_rad_s[0] time", r[0], unit="s", lo=0.0, lo_open=False)
            for i, r in enumerate(v)
        )
        return params.SpeedProfile(
            t,
            tuple(
                params.check_real(f"speed_profile_rad_s[{i}] speed", r[1], unit="rad/s", lo=0.0, lo_open=False)
                for i, r in enumerate(v)
            ),
        )
    if key == "speed_table":
        if (
            not isinstance(v, (list, tuple))
            or not v
            or not all(isinstance(r, (list, tuple)) and len(r) == 2 and all(params.is_number(x) for x in r) for r in v)
        ):
            raise params.ParameterError(f"case {label!r}: speed_table = {v!r}: expected [[t_s, rpm], ...] of numbers")
        t, rpm = zip(*[(float(a), float(b)) for a, b in v])
        return params.SpeedProfile.table(t, rpm)
    to_rad = 2 * math.pi if key == "shaft_speed_hz" else params.RPM
    if isinstance(v, (list, tuple)):
        if len(v) != 2:
            raise params.ParameterError(f"case {label!r}: {key} = {v!r}: expected a number or [start, end]")
        rate = params.check_real("run_up_rpm_per_s", raw.get("run_up_rpm_per_s", THESIS_RUN_UP_RPM_PER_S), unit="RPM/s", lo=0.0)
        unit = "Hz" if key == "shaft_speed_hz" else "RPM"
        if all(params.is_number(x) for x in v) and not float(v[1]) > float(v[0]):
            raise params.ParameterError(
                f"case {label!r}: {key} = {list(v)!r}: a run-up's end speed must exceed its "
                f"start ({float(v[1]):g} {unit} <= {float(v[0]):g} {unit}); for a falling or "
                "any other profile give speed_table = [[t_s, rpm], ...]"
            )
        return params.SpeedProfile.linear(
            params.check_real(key, v[0], lo=0.0, lo_open=False) * to_rad,
            params.check_real(key, v[1], lo=0.0) * to_rad,
            rate * params.RPM,
        )
    return params.SpeedProfile.constant(params.check_real(key, v, lo=0.0, lo_open=False) * to_rad)


def film_model_of(raw, rotor=False):
    """The case's film_model: as given, else the default of its kind. A rotor case with open ends runs the
    finite-length film, the physical one at the L/D of 0.3 to 0.7 where turbocharger bearings run (docs/films.md,
    "Short or finite"); a point-mass or finite-element case runs the short film, the thesis's model, and so
    do sealed ends (``outer_seal_leakage``), which the short film alone carries."""
    if "film_model" in raw:
        return raw["film_model"]
    return "finite" if rotor and raw.get("outer_seal_leakage") is None else params.FilmOptions.film_model


def _options(label, raw, rotor=False):
    FO = params.FilmOptions  # its fields' defaults are the keys' (the film model's: film_model_of)
    return params.FilmOptions(
        wedge=raw.get("wedge", FO.wedge),
        shear=raw.get("shear", FO.shear),
        edge_pressure=raw.get("edge_pressure", FO.edge_pressure),
        cavitation_margin=raw.get("cavitation_margin", FO.cavitation_margin),
        film_model=film_model_of(raw, rotor),
        torque=raw.get("torque", FO.torque),
        outer_seal_leakage=raw.get("outer_seal_leakage", FO.outer_seal_leakage),
    )


def flag(label, raw, key, default):
    return params.check_bool(f"case {label!r}: {key}", raw.get(key, default))


SH = params.Shared  # its fields' defaults are the case keys' (one place for each)
RUN = params.RunSettings  # the run's defaults


GEOMETRY_KEYS = ("R_shaft", "R_ring_outer", "C_inner", "C_outer", "L_inner", "L_outer", "mu_inner", "mu_outer")


def from_keys(label, raw):
    """The :class:`frbfast.params.PointMassCase` of checked keys: the shared records (:func:`shared_of`) on
    a point-mass shaft."""
    s = shared_of(label, raw)
    shaft = params.PointMassShaft(
        need(label, raw, "m_shaft"), raw.get("unbalance_kgm", params.PointMassShaft.unbalance_kgm), s.unbalance_tangential
    )
    return params.PointMassCase(name=label, frb=s.frb, shaft=shaft, run=s.run, options=s.options, drag=s.drag, gravity=s.gravity)


def shared_of(label, raw, rotor=False):
    """The :class:`frbfast.params.Shared` of checked keys: the FRB, the run, the formulation, the physics
    switches and the unbalance's run-up term (``rotor``: the keys are a rotor case's, whose film model
    defaults to the finite film, :func:`film_model_of`)."""
    return params.Shared(
        frb=frb_of(label, raw),
        run=run_of(label, raw),
        options=_options(label, raw, rotor),
        drag=flag(label, raw, "drag", SH.drag),
        gravity=raw.get("gravity", SH.gravity),
        unbalance_tangential=flag(label, raw, "unbalance_tangential", SH.unbalance_tangential),
    )


def frb_of(label, raw):
    """The :class:`frbfast.params.FRB` of checked keys: geometry, films' viscosities, ring and the oil's
    thermal model (with an oil the films start at its viscosity at the supply temperature)."""
    thermal = thermal_params.from_keys(label, raw)
    if thermal is not None:
        mu = thermal.oil.viscosity(thermal.oil_supply_temperature_c)
        raw = dict(raw, mu_inner=mu, mu_outer=mu)
    geo = params.FRBGeometry(**{k: need(label, raw, k) for k in GEOMETRY_KEYS})
    rotation = raw.get("ring_rotation", params.Ring.ring_rotation)
    ring = params.Ring(need(label, raw, "m_ring"), need(label, raw, "I_ring"), rotation)
    return params.FRB(geo, ring, thermal)


def run_of(label, raw):
    """The :class:`frbfast.params.RunSettings` of checked keys (the film method defaults to "exact" for
    sealed ends, which the tables do not carry)."""
    return params.RunSettings(
        speed=_speed(label, raw),
        t_end=raw.get("t_end"),
        rtol=raw.get("rtol", RUN.rtol),
        atol=raw.get("atol", RUN.atol),
        output_dt=raw.get("output_dt", RUN.output_dt),
        film=raw.get("film", RUN.film if raw.get("outer_seal_leakage") is None else "exact"),
        rectangle_points=raw.get("rectangle_points", RUN.rectangle_points),
    )


def case_keys(case):
    """The flat case keys (SI values) that rebuild a point-mass case exactly (:func:`build`)."""
    d = shared_keys(case)
    d.update(m_shaft=case.shaft.m_shaft, unbalance_kgm=case.shaft.unbalance_kgm)
    return d


def shared_keys(shared):
    """The flat case keys (SI values) of a :class:`frbfast.params.Shared` record, or of what a point-mass
    case shares with it (:func:`shared_of` rebuilds it exactly)."""
    o, run = shared.options, shared.run
    d = frb_keys(shared.frb)
    d.update(
        unbalance_tangential=shared.unbalance_tangential,
        speed_profile_rad_s=[[float(t), float(w)] for t, w in zip(run.speed.t_s, run.speed.w_rad_s)],
        wedge=o.wedge,
        shear=o.shear,
        edge_pressure=o.edge_pressure,
        cavitation_margin=o.cavitation_margin,
        film_model=o.film_model,
        torque=o.torque,
        drag=shared.drag,
        gravity=shared.gravity,
        rtol=run.rtol,
        atol=run.atol,
        output_dt=run.output_dt,
        film=run.film,
    )
    if run.rectangle_points != RUN.rectangle_points:
        d["rectangle_points"] = run.rectangle_points
    if run.t_end is not None:
        d["t_end"] = run.t_end
    if o.outer_seal_leakage is not None:  # written only where it is not the default (open ends)
        d["outer_seal_leakage"] = o.outer_seal_leakage
    return d


def frb_keys(frb):
    """The flat case keys (SI values) of a :class:`frbfast.params.FRB` (:func:`frb_of` rebuilds it exactly)."""
    d = {k: getattr(frb.geometry, k) for k in GEOMETRY_KEYS}
    d.update(m_ring=frb.ring.m_ring, I_ring=frb.ring.I_ring)
    if frb.ring.locked:  # written only where it is not the default (floating)
        d["ring_rotation"] = frb.ring.ring_rotation
    if frb.thermal is not None:
        d.update(frb.thermal.case_keys())
    return d
