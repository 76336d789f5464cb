"""A finite-element case (:class:`frbfast.cases.BeamCaseSpec`: a shaft of segments, a hinge and one FRB, as the
thesis's demonstrator) meshed and assembled into its :class:`frbfast.models.rotor_frb.RotorCase`."""

from __future__ import annotations

import math
from dataclasses import replace

from .. import params
from ..cases.demonstrator import BEAM_ELEMENT_MAX_M, DEMONSTRATOR_BEARING_NODE, DEMONSTRATOR_SEGMENT_LENGTHS, DEMONSTRATOR_SPLIT
from . import beam
from .rotor_frb import RotorCase, run_options_of


def _is_demonstrator(segments):
    """True for the thesis demonstrator's segment lengths (table 4.4), which the thesis's element split fits."""
    return len(segments) == len(DEMONSTRATOR_SEGMENT_LENGTHS) and all(
        abs(float(s[0]) - d) < 1e-12 for s, d in zip(segments, DEMONSTRATOR_SEGMENT_LENGTHS)
    )


def _sections(spec):
    """(sections, words) of a finite-element case's shaft: the thesis's element split for the demonstrator's
    segments, else each segment in equal elements of at most BEAM_ELEMENT_MAX_M."""
    secs, words = [], []
    demo = _is_demonstrator(spec.segments)
    for k, seg in enumerate(spec.segments):
        length, radius = float(seg[0]), float(seg[1])
        n, els = DEMONSTRATOR_SPLIT[k] if demo else (max(1, math.ceil(length / BEAM_ELEMENT_MAX_M - 1e-9)), None)
        if els is not None:
            secs += [beam.Section(el, radius, density=spec.density, youngs_modulus=spec.youngs_modulus) for el in els]
            words.append(" + ".join(f"{el * 1e3:g}" for el in els) + f" mm (r {radius * 1e3:g} mm)")
        else:
            secs.append(beam.Section(length, radius, density=spec.density, youngs_modulus=spec.youngs_modulus, n_elements=n))
            words.append(f"{n} x {length / n * 1e3:g} mm (r {radius * 1e3:g} mm)")
    return secs, words


def from_spec(spec, n_modes=None, timoshenko=None, bearing_node=None):
    """A :class:`RotorCase` from a :class:`frbfast.cases.BeamCaseSpec`: a hinge at node 0 and one FRB; the
    thesis demonstrator's element split for its segments (above), with the FRB on node 7 unless given; any
    other shaft in equal elements of at most BEAM_ELEMENT_MAX_M per segment, with its FRB's node given
    (``bearing_node``). ``n_modes`` Craig-Bampton modes, 0 for the full model; defaults from the spec."""
    n_modes = spec.n_modes if n_modes is None else n_modes
    timoshenko = spec.timoshenko if timoshenko is None else timoshenko
    node = spec.bearing_node if bearing_node is None else bearing_node
    secs, words = _sections(spec)
    n_el = sum(s.n_elements for s in secs)
    demo = _is_demonstrator(spec.segments)
    if node is None and not demo:
        raise params.ParameterError(
            f"case {spec.name!r}: bearing_node: give the node of the FRB journal (0 .. {n_el}; "
            f"the shaft's {n_el} elements: {', '.join(words)})"
        )
    node = DEMONSTRATOR_BEARING_NODE if node is None else int(node)
    what = "demonstrator shaft" if demo else "finite-element shaft"
    rot = beam.assemble(
        secs,
        supports=[beam.Support(0, "hinge")],
        bearing_nodes=[node],
        shear=bool(timoshenko),
        unbalance_kgm=1.0,
        description=f"{what}, {n_el} elements, FRB at node {node}",
    )
    if n_modes:
        rot = rot.reduce(n_modes)
    notes = tuple(spec.assumptions) + (
        f"elements: {', '.join(words)}; hinge at node 0, FRB at node {node}; unbalance distributed over the shaft by mass",
    )
    made_from = replace(
        spec,
        n_modes=int(n_modes or 0),
        timoshenko=bool(timoshenko),
        bearing_node=spec.bearing_node if bearing_node is None else int(bearing_node),
    )
    return RotorCase(
        name=spec.name,
        rotor=rot,
        frbs=(spec.shared.frb,),
        notes=notes,
        unbalance_scale=spec.unbalance_kgm,
        spec=made_from,
        **run_options_of(spec.shared),
    )
