"""Rotor cases: a shaft of sections, rigid wheels and several FRBs at axial positions, read from TOML.

A rotor case (the bundled ``turbocharger``, ``turbocharger.toml`` beside this file) is a TOML table
with the FRB and run keys of a point-mass case (shared by every FRB: geometry, oils, ring, speed,
film options; the film model defaults to the finite-length film here: :func:`frbfast.cases.point_mass.film_model_of`)
and these rotor keys, SI units, axial positions z from the left end of the shaft
(the compressor nose of a turbocharger):

    shaft                [[length, r_outer], ...] or [[length, r_outer, r_inner], ...] (m), left to right
    density, youngs_modulus     the shaft's steel (kg/m^3, Pa)
    disks                [{name, z, mass, Ip, Id, unbalance_kgm, unbalance_phase_deg}, ...]: rigid wheels
                         (kg, kg m^2, kg m; the phase in degrees ahead of the reference unbalance angle)
    frbs                 [{name, z, <its own FRB keys>}, ...]: the FRBs' journal centres and what differs
                         from the shared FRB keys (R_shaft defaults to the shaft's radius at z)
    probe                {name, z}: where the waterfall is taken (a test rig's proximity probe)
    n_modes, timoshenko, element_length_max   the finite-element model (0 modes: the full model)
    assumptions, sources [text, ...]: what is assumed and where the numbers come from (recorded with runs)

The rotor itself is assembled by :func:`frbfast.models.rotor_case.build`; this module only
validates the data (every error names the key, the value and what is allowed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .. import params
from . import point_mass

MAX_ELEMENTS = 2000  # shaft elements of a rotor model (8,004 degrees of freedom)
ROTOR_ONLY_KEYS = {
    "shaft": "[[length, r_outer(, r_inner)], ...] shaft sections from the left end (m)",
    "density": "shaft density (kg/m^3)",
    "youngs_modulus": "shaft Young's modulus (Pa)",
    "disks": "[{name, z, mass, Ip, Id, unbalance_kgm, unbalance_phase_deg}, ...] rigid wheels",
    "frbs": "[{name, z, <FRB keys that differ>}, ...] the FRBs at their journal centres (m)",
    "probe": "{name, z}: the measurement point of the waterfall (m)",
    "n_modes": "Craig-Bampton modes (0: the full model)",
    "timoshenko": "shear deformation (bool)",
    "element_length_max": "longest shaft element (m)",
    "assumptions": "[text, ...]: values assumed where the sources are silent",
    "sources": "[text, ...]: where the numbers come from",
}
DISK_KEYS = ("name", "z", "mass", "Ip", "Id", "unbalance_kgm", "unbalance_phase_deg")
FRB_ENTRY_KEYS = ("name", "z")
DEFAULT_ELEMENT_LENGTH_M = 6e-3
DEFAULT_N_MODES = 8


@dataclass(frozen=True)
class RotorSpec:
    """A validated rotor case (module doc). ``shared`` (a :class:`frbfast.params.Shared`) holds the FRB
    keys at the case's top level, the run and the formulation; ``frbs`` the per-FRB entries {name, z,
    overrides}."""

    name: str
    shared: params.Shared
    shaft: tuple
    density: float
    youngs_modulus: float
    disks: tuple
    frbs: tuple
    probe: dict
    n_modes: int = DEFAULT_N_MODES
    timoshenko: bool = False
    element_length_max: float = DEFAULT_ELEMENT_LENGTH_M
    assumptions: tuple = ()
    sources: tuple = ()
    description: str = ""

    @property
    def length(self):
        """Shaft length (m)."""
        return float(sum(s[0] for s in self.shaft))

    @property
    def run(self):
        """The run's settings (:class:`frbfast.params.RunSettings`), shared by every FRB."""
        return self.shared.run

    def frb_records(self):
        """One :class:`frbfast.params.FRB` per entry: the shared FRB keys with the entry's own."""
        base = point_mass.frb_keys(self.shared.frb)
        out = []
        for f in self.frbs:
            keys = dict(base)
            keys.update({k: v for k, v in f.items() if k not in FRB_ENTRY_KEYS})
            out.append(point_mass.frb_of(f"{self.name}:{f['name']}", keys))
        return tuple(out)


def parse(label, raw):
    """A :class:`RotorSpec` from a flat dict of case keys (checked against the rotor case's keys)."""
    shaft = _shaft(label, raw.get("shaft"))
    length = sum(s[0] for s in shaft)
    disks = tuple(_disk(label, k, d, length) for k, d in enumerate(_list(label, raw, "disks")))
    entries = _list(label, raw, "frbs")
    if len(entries) < 1:
        raise params.ParameterError(f"case {label!r}: frbs = {entries!r}: give at least one FRB {{name, z}}")
    frbs = []
    names = set()
    for k, f in enumerate(entries):
        f = _frb_entry(label, k, f, length)
        if f["name"] in names:
            raise params.ParameterError(f"case {label!r}: frbs[{k}] name = {f['name']!r}: used twice; names must differ")
        names.add(f["name"])
        if "R_shaft" not in f and "R_shaft" not in raw:
            f["R_shaft"] = radius_at(shaft, f["z"])
        if "oil" in raw and ("mu_inner" in f or "mu_outer" in f):
            raise params.ParameterError(
                f"case {label!r}: frbs[{k}] sets a viscosity, but the case has an oil "
                f"(oil = {raw['oil']!r}): its films' viscosities follow their temperatures; "
                "remove mu_inner / mu_outer from the FRB entry"
            )
        frbs.append(f)
    zs = [f["z"] for f in frbs]
    if len(set(zs)) != len(zs):
        raise params.ParameterError(f"case {label!r}: two FRBs at the same z ({zs}); each needs its own journal")
    shared = dict(raw)
    for k in ROTOR_ONLY_KEYS:
        shared.pop(k, None)
    if "R_shaft" not in shared:
        shared["R_shaft"] = frbs[0]["R_shaft"]  # set above: its own or the shaft's radius at z
    shared = point_mass.shared_of(label, shared, rotor=True)
    probe = raw.get("probe", {"name": "left end", "z": 0.0})
    if not isinstance(probe, dict) or set(probe) - {"name", "z"} or "z" not in probe:
        raise params.ParameterError(f"case {label!r}: probe = {probe!r}: expected {{name = ..., z = <m>}}")
    probe = {
        "name": str(probe.get("name", "probe")),
        "z": params.check_real("probe z", probe["z"], unit="m", lo=0.0, hi=length, lo_open=False),
    }
    el = params.positive("element_length_max", raw.get("element_length_max", DEFAULT_ELEMENT_LENGTH_M), "m")
    n_el = length / el
    if n_el > MAX_ELEMENTS:
        n_dof = 4 * (n_el + 1)
        raise params.ParameterError(
            f"case {label!r}: element_length_max = {el:g} m cuts the {length:g} m shaft into "
            f"about {n_el:,.0f} elements ({n_dof:,.0f} degrees of freedom, dense matrices of "
            f"about {3 * n_dof**2 * 8 / 2**30:,.3g} GiB); allowed at most {MAX_ELEMENTS:,} "
            f"elements: element_length_max >= {length / MAX_ELEMENTS:.3g} m"
        )
    spec = RotorSpec(
        name=label,
        shared=shared,
        shaft=shaft,
        density=params.positive("density", raw.get("density"), "kg/m^3"),
        youngs_modulus=params.positive("youngs_modulus", raw.get("youngs_modulus"), "Pa"),
        disks=disks,
        frbs=tuple(frbs),
        probe=probe,
        n_modes=params.check_int("n_modes", raw.get("n_modes", DEFAULT_N_MODES), lo=0),
        timoshenko=params.check_bool("timoshenko", raw.get("timoshenko", False)),
        element_length_max=el,
        assumptions=check_texts(label, raw, "assumptions"),
        sources=check_texts(label, raw, "sources"),
        description=str(raw.get("description", "")),
    )
    spec.frb_records()  # every FRB's own keys validated now, not when the rotor is built
    return spec


def keys_of(spec):
    """The flat case keys that rebuild ``spec``."""
    d = point_mass.shared_keys(spec.shared)
    d.update(
        shaft=[list(s) for s in spec.shaft],
        density=spec.density,
        youngs_modulus=spec.youngs_modulus,
        disks=[dict(x) for x in spec.disks],
        frbs=[dict(f) for f in spec.frbs],
        probe=dict(spec.probe),
        n_modes=spec.n_modes,
        timoshenko=spec.timoshenko,
        element_length_max=spec.element_length_max,
    )
    if spec.description:
        d["description"] = spec.description
    if spec.assumptions:
        d["assumptions"] = list(spec.assumptions)
    if spec.sources:
        d["sources"] = list(spec.sources)
    return d


def radius_at(shaft, z):
    """Outer radius (m) of the section of ``shaft`` ((length, r_outer, ...), ...) at z (m; the left
    section at a border)."""
    return radius_at_section(shaft, z)[0]


def radius_at_section(shaft, z):
    """(r_outer, r_inner) (m) of the section of ``shaft`` at z (m; the left section at a border)."""
    edge = 0.0
    for s in shaft:
        edge += s[0]
        if z <= edge + 1e-12:
            break
    return float(s[1]), float(s[2]) if len(s) > 2 else 0.0


def _list(label, raw, key):
    v = raw.get(key, [])
    if not isinstance(v, (list, tuple)):
        raise params.ParameterError(f"case {label!r}: {key} = {v!r}: expected a list of tables ({ROTOR_ONLY_KEYS[key]})")
    return list(v)


def check_texts(label, raw, key):
    """The list of texts at ``key`` of a case (default none), ParameterError if it is anything else."""
    v = raw.get(key, [])
    if not isinstance(v, (list, tuple)) or not all(isinstance(x, str) for x in v):
        raise params.ParameterError(f"case {label!r}: {key} = {v!r}: expected a list of texts")
    return tuple(v)


def _shaft(label, segs):
    if not segs or not isinstance(segs, (list, tuple)):
        raise params.ParameterError(f"case {label!r}: shaft = {segs!r}: expected [[length, r_outer(, r_inner)], ...] in m")
    out = []
    for k, seg in enumerate(segs):
        if not isinstance(seg, (list, tuple)) or len(seg) not in (2, 3):
            raise params.ParameterError(
                f"case {label!r}: shaft[{k}] = {seg!r}: expected [length, r_outer] or [length, r_outer, r_inner] in m"
            )
        length = params.positive(f"shaft[{k}] length", seg[0], "m")
        r_out = params.positive(f"shaft[{k}] r_outer", seg[1], "m")
        r_in = (
            0.0
            if len(seg) == 2
            else params.check_real(f"shaft[{k}] r_inner", seg[2], unit="m", lo=0.0, hi=r_out, lo_open=False, hi_open=True)
        )
        out.append((float(length), float(r_out)) if len(seg) == 2 else (float(length), float(r_out), float(r_in)))
    return tuple(out)


def _disk(label, k, d, length):
    if not isinstance(d, dict):
        raise params.ParameterError(f"case {label!r}: disks[{k}] = {d!r}: expected a table {{{', '.join(DISK_KEYS)}}}")
    bad = [x for x in d if x not in DISK_KEYS]
    if bad:
        raise params.ParameterError(f"case {label!r}: disks[{k}]: unknown key {bad[0]!r}; allowed {', '.join(DISK_KEYS)}")
    what = f"disks[{k}]"
    for need in ("z", "mass"):
        if need not in d:
            raise params.ParameterError(f"case {label!r}: {what}: missing key {need!r}")
    out = {
        "name": str(d.get("name", f"disk {k + 1}")),
        "z": params.check_real(f"{what} z", d["z"], unit="m", lo=0.0, hi=length, lo_open=False),
        "mass": params.positive(f"{what} mass", d["mass"], "kg"),
    }
    for key, unit in (("Ip", "kg m^2"), ("Id", "kg m^2"), ("unbalance_kgm", "kg m")):
        out[key] = params.check_real(f"{what} {key}", d.get(key, 0.0), unit=unit, lo=0.0, lo_open=False)
    out["unbalance_phase_deg"] = params.check_real(
        f"{what} unbalance_phase_deg", d.get("unbalance_phase_deg", 0.0), unit="deg", lo=-360.0, hi=360.0, lo_open=False
    )
    return out


FRB_OWN_KEYS = (
    "R_shaft",
    "R_ring_outer",
    "C_inner",
    "C_outer",
    "L_inner",
    "L_outer",
    "mu_inner",
    "mu_outer",
    "m_ring",
    "I_ring",
    "ring_rotation",  # what an FRB entry may set for itself (the rest is shared by the run)
    "shaft_temperature_c",
    "housing_temperature_c",
    "h_shaft_w_m2k",
    "h_ring_w_m2k",
    "h_housing_w_m2k",
    "c_ring_j_kgk",
)  # its surroundings' temperatures and heat transfer, under a shared oil


def _frb_entry(label, k, f, length):
    if not isinstance(f, dict) or "z" not in f:
        raise params.ParameterError(f"case {label!r}: frbs[{k}] = {f!r}: expected a table {{name = ..., z = <m>, ...}}")
    bad = [x for x in f if x not in FRB_ENTRY_KEYS and x not in FRB_OWN_KEYS]
    if bad:
        shared = bad[0] in point_mass.POINT_MASS_KEYS
        raise params.ParameterError(
            f"case {label!r}: frbs[{k}]: "
            + (f"{bad[0]!r} " if shared else f"unknown key {bad[0]!r}; ")
            + (
                "is a run option every FRB shares (speed, formulation, tolerances, ...); set it at the case's top level; "
                if shared
                else ""
            )
            + f"an FRB entry takes name, z and {', '.join(FRB_OWN_KEYS)}"
        )
    out = dict(f)
    out["name"] = str(f.get("name", f"FRB {k + 1}"))
    out["z"] = params.check_real(f"frbs[{k}] z", f["z"], unit="m", lo=0.0, hi=length, lo_open=False)
    return out


def phase_rad(disk):
    """A disk entry's unbalance phase in rad."""
    return math.radians(disk["unbalance_phase_deg"])
