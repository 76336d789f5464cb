"""Cases: the bundled thesis parameter sets and user TOML files, validated into parameters.

A case is a flat TOML table of SI values (see ``thesis.toml`` beside this file). ``load_case``
takes a bundled name (``verification``, ``point_mass``, ``demonstrator``, ``sensitivity`` from the
thesis; ``turbocharger``, a rotor case: :mod:`frbfast.cases.rotor`), a
path to a TOML file (one flat case, or ``path.toml:section``), and ``--set`` style overrides.
A user file may start from a bundled case with ``base = "point_mass"``. Unknown keys are
refused with the nearest allowed key, so a typo never passes silently.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from .. import params, thermal_params
from . import point_mass, rotor
from .point_mass import NOT_USED, POINT_MASS_KEYS, SPEED_KEYS, THESIS_RUN_UP_RPM_PER_S  # noqa: F401
from .rotor import RotorSpec

BUNDLED = ("thesis.toml", "turbocharger.toml", "semi_floating.toml")  # a section's base: one in an earlier file
BEAM_KEYS = dict(
    {k: v for k, v in POINT_MASS_KEYS.items() if k != "m_shaft"},  # the shaft's mass: its elements'
    **thermal_params.THERMAL_KEYS,
    density="shaft density (kg/m^3)",
    youngs_modulus="Young's modulus (Pa)",
    segments="[[length, radius], ...] (m)",
    n_modes="Craig-Bampton modes of the shaft (0: full model)",
    timoshenko="shear deformation (bool)",
    bearing_node="node of the FRB journal",
    assumptions="[text, ...]: values assumed where the source is silent (recorded with runs)",
)
ROTOR_KEYS = dict(
    {k: v for k, v in POINT_MASS_KEYS.items() if k not in ("m_shaft", "unbalance_kgm")},
    **rotor.ROTOR_ONLY_KEYS,
    **thermal_params.THERMAL_KEYS,
)
SWEEP_KEYS = {
    "description": "free text",
    "reference": "base case",
    "outputs": "reported outputs",
    "variants": "list of {name = ..., key = value, ...}",
}


@dataclass(frozen=True)
class BeamCaseSpec:
    """A finite-element shaft case (the demonstrator): its FRB, run and formulation (``shared``, a
    :class:`frbfast.params.Shared`), the unbalance (kg m, distributed over the shaft by mass) and the
    shaft's data.

    The finite-element rotor model itself is built by the beam model; point-mass tools refuse it.
    """

    name: str
    shared: params.Shared
    unbalance_kgm: float
    density: float
    youngs_modulus: float
    segments: tuple
    assumptions: tuple = ()
    n_modes: int = 8
    timoshenko: bool = False
    bearing_node: int | None = None

    @property
    def run(self):
        """The run's settings (:class:`frbfast.params.RunSettings`)."""
        return self.shared.run


@dataclass(frozen=True)
class SensitivityStudy:
    """A one-at-a-time study: a reference case and named variants of it."""

    name: str
    reference: params.PointMassCase
    variants: tuple  # ((name, PointMassCase), ...)
    outputs: tuple = ()


def bundled_names():
    """Names of the bundled cases."""
    return tuple(bundled_sections())


def bundled_descriptions():
    """{name: {"kind": case type, "description": text}} of the bundled cases."""
    out = {}
    for name, raw in bundled_sections().items():
        out[name] = {"kind": type(build(name, dict(raw))).__name__, "description": raw.get("description", "")}
    return out


def bundled_sections():
    out = {}
    for name in BUNDLED:
        for section, raw in tomllib.loads(resources.files(__package__).joinpath(name).read_text()).items():
            if "base" in raw:  # a bundled case built on one before it: its keys, then this section's
                raw = dict(out[raw["base"]], **{k: v for k, v in raw.items() if k != "base"})
            out[section] = raw
    return out


def parse_override(item):
    """'key=value' -> (key, value), the value read as TOML (numbers, bools, lists) or a bare string."""
    if "=" not in item:
        raise params.ParameterError(f"--set {item!r}: expected key=value")
    key, text = (s.strip() for s in item.split("=", 1))
    try:
        value = tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        value = text
    return key, value


def load_case(name, overrides=None):
    """Load a case by bundled name or TOML path, with optional overrides.

    Parameters
    ----------
    name : str or Path
        A bundled name, ``path.toml``, or ``path.toml:section``.
    overrides : dict or list of "key=value", optional

    Returns
    -------
    PointMassCase, BeamCaseSpec, RotorSpec or SensitivityStudy
    """
    if isinstance(overrides, (list, tuple)):
        overrides = dict(parse_override(o) for o in overrides)
    if overrides is not None and not isinstance(overrides, dict):
        raise params.ParameterError(f"overrides = {overrides!r}: expected a dict {{key: value}} or a list of 'key=value' texts")
    overrides = dict(overrides or {})
    if "base" in overrides:
        raise params.ParameterError(
            f"--set base = {overrides['base']!r}: base is read from a case file only (the "
            "bundled case the file builds on); run that case instead: frbfast runup "
            f"{overrides['base']}"
        )
    raw, label = raw_case(str(name))
    _one_viscosity(label, overrides, "--set")
    if "oil" not in overrides and any(k in overrides for k in ("mu_inner", "mu_outer")):
        _one_viscosity(label, dict(raw, **overrides), "the case and --set")
    raw = dict(raw)
    if any(k in SPEED_KEYS for k in overrides):  # a new speed replaces the case's own
        for k in SPEED_KEYS:
            raw.pop(k, None)
    raw.update(overrides)
    return build(label, raw)


def read_toml(path, what="case file"):
    """The parsed TOML file at ``path``; ParameterError naming ``what`` and the file if it is not valid TOML."""
    text = params.read_text(path, what, "a .toml file (or a bundled case name)")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise params.ParameterError(f"{what} {str(path)!r}: not valid TOML ({exc})") from None


def file_and_section(name):
    """(path, section) of a case named ``path.toml`` or ``path.toml:section`` (a file whose own name
    holds a ":" is a path; section "" for none)."""
    if Path(name).exists():
        return name, ""
    path, _, section = name.partition(":")
    return path, section


def raw_case(name):
    bundled = bundled_sections()
    if name in bundled:
        return bundled[name], name
    path, section = file_and_section(name)
    p = Path(path)
    if not p.exists():
        raise params.ParameterError(f"case {name!r}: neither a bundled case ({', '.join(bundled)}) nor a file")
    data = read_toml(p)
    if section:
        if section not in data:
            raise params.ParameterError(f"case file {str(p)!r}: no section [{section}]; has {', '.join(data)}")
        data, label = data[section], f"{p.stem}:{section}"
    else:
        label = p.stem
    _one_viscosity(label, data, f"case file {str(p)!r}")
    if "base" in data:
        base = data["base"]
        if base not in bundled:
            raise params.ParameterError(f"case {label!r}: base = {base!r}: allowed {', '.join(bundled)}")
        merged = dict(bundled[base])
        merged.update({k: v for k, v in data.items() if k != "base"})
        data = merged
    return data, label


def _one_viscosity(label, keys, where):
    """Refuse an oil together with a viscosity: the oil's viscosity follows the films' temperatures, so a
    mu_inner or mu_outer beside it would be dropped without a word."""
    mus = [k for k in ("mu_inner", "mu_outer") if keys.get(k) is not None]
    if "oil" in keys and mus:
        raise params.ParameterError(
            f"case {label!r}: {where} gives oil = {keys['oil']!r} and {', '.join(mus)}: with an "
            "oil the viscosities follow the films' temperatures; give the oil (a thermal "
            f"run) or {' and '.join(mus)} (an isothermal run), not both"
        )


def build(label, raw):
    """Validated case object from a flat dict of case keys."""
    if "variants" in raw or "reference" in raw:
        return _sensitivity(label, raw)
    if "frbs" in raw or "disks" in raw or "shaft" in raw:
        point_mass.check_keys(label, raw, ROTOR_KEYS)
        return rotor.parse(label, raw)
    if "segments" in raw:
        return _beam(label, raw)
    return point_mass.build(label, raw)


def _beam(label, raw):
    point_mass.check_keys(label, raw, BEAM_KEYS)
    segs = raw.get("segments")
    if not segs or not isinstance(segs, (list, tuple)):
        raise params.ParameterError(f"case {label!r}: segments = {segs!r}: expected [[length, radius], ...] in m")
    for k, seg in enumerate(segs):
        if not isinstance(seg, (list, tuple)) or len(seg) != 2:
            raise params.ParameterError(f"case {label!r}: segments[{k}] = {seg!r}: expected [length, radius] in m")
        params.positive(f"segments[{k}] length", seg[0], "m")
        params.positive(f"segments[{k}] radius", seg[1], "m")
    assumptions = list(rotor.check_texts(label, raw, "assumptions"))
    raw = dict(raw)
    if "R_shaft" not in raw:
        raw["R_shaft"] = float(segs[-1][1])
        assumptions.append(f"R_shaft = {raw['R_shaft']:g} m: the radius of the last segment, the journal the FRB rides on")
    return BeamCaseSpec(
        name=label,
        shared=point_mass.shared_of(label, raw),
        unbalance_kgm=params.check_real(
            "unbalance_kgm", raw.get("unbalance_kgm", params.PointMassShaft.unbalance_kgm), unit="kg m", lo=0.0, lo_open=False
        ),
        density=params.positive("density", point_mass.need(label, raw, "density"), "kg/m^3"),
        youngs_modulus=params.positive("youngs_modulus", point_mass.need(label, raw, "youngs_modulus"), "Pa"),
        segments=tuple(tuple(s) for s in segs),
        assumptions=tuple(assumptions),
        n_modes=params.check_int("n_modes", raw.get("n_modes", 8), lo=0),
        timoshenko=point_mass.flag(label, raw, "timoshenko", False),
        bearing_node=(None if raw.get("bearing_node") is None else params.check_int("bearing_node", raw["bearing_node"], lo=0)),
    )


def _sensitivity(label, raw):
    point_mass.check_keys(label, raw, SWEEP_KEYS)
    ref_name = raw.get("reference")
    if ref_name is None:
        raise params.ParameterError(f"case {label!r}: missing key 'reference'")
    ref_raw, ref_label = raw_case(ref_name)
    reference = build(ref_label, dict(ref_raw))
    variants = []
    for i, v in enumerate(raw.get("variants", ())):
        v = dict(v)
        vname = v.pop("name", f"variant {i + 1}")
        merged = dict(ref_raw)
        merged.update(v)
        variants.append((vname, build(f"{label}:{vname}", merged)))
    return SensitivityStudy(name=label, reference=reference, variants=tuple(variants), outputs=tuple(raw.get("outputs", ())))


# ------------------------------------------------------------------- a case as keys and TOML


def case_keys(case):
    """The flat case keys (SI values) that rebuild ``case`` exactly: ``build(case.name, case_keys(case))``
    gives an equal case. What a run store records, so that a run can be read back without the
    file or the overrides that made it. Takes a PointMassCase, a BeamCaseSpec or a RotorSpec."""
    if isinstance(case, RotorSpec):
        return rotor.keys_of(case)
    if isinstance(case, BeamCaseSpec):
        d = point_mass.shared_keys(case.shared)
        d.update(
            unbalance_kgm=case.unbalance_kgm,
            density=case.density,
            youngs_modulus=case.youngs_modulus,
            segments=[list(s) for s in case.segments],
            n_modes=case.n_modes,
            timoshenko=case.timoshenko,
        )
        if case.bearing_node is not None:
            d["bearing_node"] = case.bearing_node
        if case.assumptions:
            d["assumptions"] = list(case.assumptions)
        return d
    if not isinstance(case, params.PointMassCase):
        raise params.ParameterError(
            f"case {getattr(case, 'name', case)!r}: only point-mass and bundled-style "
            f"finite-element cases can be written as case keys, not {type(case).__name__}"
        )
    return point_mass.case_keys(case)


def to_toml(keys, header=""):
    """A flat dict of case keys as TOML text (floats written to round-trip exactly)."""
    lines = [f"# {h}" for h in header.splitlines()] if header else []
    lines += [f"{k} = {_toml_value(v)}" for k, v in keys.items()]
    return "\n".join(lines) + "\n"


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise params.ParameterError(f"case value {v!r}: not a finite number")
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise params.ParameterError(f"case value {v!r}: cannot be written as TOML ({type(v).__name__})")


def from_toml(name, text):
    """The case that :func:`to_toml` wrote (``name`` becomes its name). A record of an older frbfast may hold
    ``element_groups`` (the source's element table, which never set the mesh): dropped."""
    raw = tomllib.loads(text)
    raw.pop("element_groups", None)
    return build(name, raw)
