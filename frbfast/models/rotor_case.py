"""A rotor case from its description (:class:`frbfast.cases.rotor.RotorSpec`): the shaft meshed
into beam elements, the wheels as rigid disks, free-free on its FRBs, reduced, as a
:class:`frbfast.models.rotor_frb.RotorCase`.

Mesh: a node at every section border, wheel, FRB journal centre and probe, and each span
between them split into equal elements no longer than ``element_length_max``. No support but
the FRBs (a turbocharger's shaft floats on its two bearings; the films carry gravity). With
``n_modes`` > 0 the Craig-Bampton reduction keeps the journals' x and y physical
(:meth:`frbfast.models.beam.Rotor.reduce`); the probe's motion is expanded from the reduced
coordinates (:func:`probe_rows`).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from .. import params
from ..cases import rotor as rotor_spec
from . import beam
from .rotor_frb import RotorCase, run_options_of


def mesh(spec):
    """(sections for :func:`frbfast.models.beam.assemble`, node positions z (m), node of a position)."""
    marks = {0.0, spec.length}
    edge = 0.0
    for s in spec.shaft:
        edge += s[0]
        marks.add(round(edge, 12))
    marks |= {round(d["z"], 12) for d in spec.disks}
    marks |= {round(f["z"], 12) for f in spec.frbs}
    marks.add(round(spec.probe["z"], 12))
    marks = sorted(m for m in marks if 0.0 <= m <= spec.length + 1e-12)
    sections, z = [], [0.0]
    for a, b in zip(marks[:-1], marks[1:]):
        if b - a < 1e-9:
            continue
        mid = rotor_spec.radius_at_section(spec.shaft, 0.5 * (a + b))
        n_el = max(1, int(math.ceil((b - a) / spec.element_length_max - 1e-9)))
        sections.append(
            beam.Section(b - a, mid[0], mid[1], density=spec.density, youngs_modulus=spec.youngs_modulus, n_elements=n_el)
        )
        z += [a + (b - a) * (k + 1) / n_el for k in range(n_el)]
    z = np.array(z)

    def node_at(pos):
        return int(np.argmin(np.abs(z - pos)))

    return sections, z, node_at


def assemble(spec, rigid_bearings=False):
    """The full finite-element :class:`frbfast.models.beam.Rotor` of a spec: free-free with the FRB
    journals as its bearings, or with ``rigid_bearings`` pinned at the journals (x and y fixed;
    the rigid-bearing natural frequencies a rotordynamicist checks first)."""
    sections, z, node_at = mesh(spec)
    disks = [
        beam.Disk(node_at(d["z"]), d["mass"], d["Ip"], d["Id"], d["unbalance_kgm"], rotor_spec.phase_rad(d)) for d in spec.disks
    ]
    frb_nodes = [node_at(f["z"]) for f in spec.frbs]
    n_el = len(z) - 1
    where = "pinned at the FRB journals" if rigid_bearings else "FRBs"
    return beam.assemble(
        sections,
        disks=disks,
        supports=[beam.Support(n, "hinge") for n in frb_nodes] if rigid_bearings else (),
        bearing_nodes=() if rigid_bearings else frb_nodes,
        shear=spec.timoshenko,
        description=f"{spec.name}: {n_el} elements, {where} at nodes {frb_nodes}, wheels at nodes {[d.node for d in disks]}",
    )


def build(spec, n_modes=None):
    """The :class:`RotorCase` of a rotor spec (``n_modes`` overrides the spec's; 0: the full model)."""
    n_modes = spec.n_modes if n_modes is None else params.check_int("n_modes", n_modes, lo=0)
    rot = assemble(spec)
    n_el = len(rot.z) - 1
    if n_modes:
        rot = rot.reduce(n_modes)
    frbs = spec.frb_records()
    notes = tuple(spec.assumptions) + (
        f"mesh: {n_el} elements (at most {spec.element_length_max * 1e3:g} mm), nodes at the section borders, "
        f"wheels, FRBs and the probe ({spec.probe['name']} at z = {spec.probe['z'] * 1e3:g} mm); free-free on the FRBs",
    )
    # the run options are the shared FRB keys' (an FRB entry's own never reach the run)
    return RotorCase(
        name=spec.name,
        rotor=rot,
        frbs=frbs,
        notes=notes,
        unbalance_scale=1.0,
        spec=replace(spec, n_modes=int(n_modes)),
        **run_options_of(spec.shared),
    )


def probe_rows(case):
    """(2, n) rows giving the probe's x and y displacement (m) from the rotor coordinates q."""
    rot = case.rotor
    node = int(np.argmin(np.abs(rot.z - case.spec.probe["z"])))  # rot.z: the mesh's node positions
    names = rot.physical_dof()
    P = rot.physical()
    return np.vstack([P[names.index(f"n{node}.x")], P[names.index(f"n{node}.y")]])
