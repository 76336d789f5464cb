"""One dispatch from a case to its model, and from a run's store record back to its case.

Each kind of case is one :class:`CaseKind`: how to recognise it, how it becomes the case a model runs,
which model builds it (a model module's ``build(case) -> Model``, :mod:`frbfast.models.contract`) and
how a store records it (the case's TOML, read back by :func:`case_from_record`). A new kind of case is
one entry in :data:`CASE_KINDS`; a new model one entry in :data:`MODELS`. Model modules are imported
only when a case needs them (their kernels compile when a run first calls them).
"""

from __future__ import annotations

import importlib
from dataclasses import replace
from typing import Callable, NamedTuple

from .. import params

# stored model name -> the module that builds it
MODELS = {
    "point_mass": "frbfast.models.point_mass",
    "point_mass_thermal": "frbfast.models.point_mass_thermal",
    "rotor_frb": "frbfast.models.rotor_frb",
    "rotor_frb_thermal": "frbfast.models.rotor_frb_thermal",
}


def model_module(name):
    """The module of a stored model name (one of :data:`MODELS`), imported now; another name raises
    :class:`frbfast.params.ParameterError` naming the known models."""
    if name not in MODELS:
        raise params.ParameterError(f"model {name!r}: not a model of this frbfast ({', '.join(MODELS)})")
    return importlib.import_module(MODELS[name])


class CaseKind(NamedTuple):
    """One kind of run-up case.

    name : str                      stored in a run's record as ``case_kind``
    is_input : callable             case -> bool: a case (or spec) of this kind as a user passes it
    is_built : callable             built case -> bool: the built case is of this kind (its record)
    build : callable                case -> the case a model runs (identity for a built one)
    model_name : callable           built case -> one of MODELS
    record_spec : callable or None  built case -> the spec its TOML records (None: not recorded)
    restore : callable              the spec read from the record's TOML -> the built case
    """

    name: str
    is_input: Callable
    is_built: Callable
    build: Callable
    model_name: Callable
    record_spec: Callable | None
    restore: Callable


def _rotor_frb():
    return importlib.import_module("frbfast.models.rotor_frb")


def _is_rotor_case(case):
    return isinstance(case, _rotor_frb().RotorCase)


def _rotor_spec_input(case):
    from ..cases import RotorSpec

    return isinstance(case, RotorSpec)


def _beam_spec_input(case):
    from ..cases import BeamCaseSpec

    return isinstance(case, BeamCaseSpec)


def _build_rotor_spec(spec, n_modes=None):
    from . import rotor_case

    return rotor_case.build(spec, n_modes=n_modes)


def _build_beam_spec(spec, n_modes=None):
    from . import beam_case

    return beam_case.from_spec(spec, n_modes=n_modes)


def _rotor_model(case):
    return "rotor_frb_thermal" if case.frbs[0].thermal is not None else "rotor_frb"


def _identity(case, n_modes=None):
    return case


CASE_KINDS = (
    CaseKind(
        "point_mass",
        is_input=lambda c: isinstance(c, params.PointMassCase),
        is_built=lambda c: isinstance(c, params.PointMassCase),
        build=_identity,
        model_name=lambda c: "point_mass_thermal" if c.frb.thermal is not None else "point_mass",
        record_spec=lambda c: c,
        restore=_identity,
    ),
    CaseKind(
        "rotor",
        is_input=lambda c: _rotor_spec_input(c),
        is_built=lambda c: _is_rotor_case(c) and _rotor_spec_input(c.spec),
        build=_build_rotor_spec,
        model_name=_rotor_model,
        record_spec=lambda c: c.spec,
        restore=_build_rotor_spec,
    ),
    CaseKind(
        "rotor_spec",
        is_input=lambda c: _beam_spec_input(c),
        is_built=lambda c: _is_rotor_case(c) and _beam_spec_input(c.spec) and len(c.frbs) == 1,
        build=_build_beam_spec,
        model_name=_rotor_model,
        record_spec=lambda c: c.spec,
        restore=_build_beam_spec,
    ),
    CaseKind(
        "rotor_matrices",
        is_input=lambda c: _is_rotor_case(c),
        is_built=lambda c: _is_rotor_case(c),
        build=_identity,
        model_name=_rotor_model,
        record_spec=None,
        restore=_identity,
    ),
)
_BY_NAME = {k.name: k for k in CASE_KINDS}


def _kind_of_input(case):
    for kind in CASE_KINDS:
        if kind.is_input(case):
            return kind
    raise params.ParameterError(
        f"case = {getattr(case, 'name', case)!r}: a run-up needs a point-mass or rotor case, got {type(case).__name__}"
    )


def built_case(case, n_modes=None):
    """The case a model runs: a point-mass or rotor case as given, a rotor or finite-element case spec
    built into its rotor case (``n_modes``: override the spec's modal reduction)."""
    return _kind_of_input(case).build(case, n_modes=n_modes)


def kind_of(case):
    """The :class:`CaseKind` of a built case (what its store records)."""
    for kind in CASE_KINDS:
        if kind.is_built(case):
            return kind
    raise params.ParameterError(f"case = {getattr(case, 'name', case)!r}: not a run-up case ({type(case).__name__})")


def model_for(case, film=None):
    """The :class:`frbfast.models.contract.Model` of a run-up case (a spec built first, with its defaults);
    ``film``: the run's film method where it is not the case's own (the model's compiled functions and
    packed parameters are then that method's; its ``case`` stays the one given)."""
    case = built_case(case)
    build = model_module(kind_of(case).model_name(case)).build
    if film is None or film == case.run.film:
        return build(case)
    return replace(build(case.with_options(film=film)), case=case)


def case_record(case):
    """What a store records of a built case: its kind and, where it has one, every parameter of its spec
    as TOML (None for a rotor given as matrices, which :func:`frbfast.results.load` then needs passed)."""
    from ..cases import case_keys, to_toml

    kind = kind_of(case)
    spec = kind.record_spec(case) if kind.record_spec is not None else None
    return dict(case_kind=kind.name, case_toml=None if spec is None else to_toml(case_keys(spec)))


def case_from_record(kind_name, spec):
    """The built case of a store's record: its kind's name and the spec read from its TOML."""
    kind = _BY_NAME.get(kind_name or "point_mass")
    if kind is None:
        raise params.ParameterError(f"case_kind = {kind_name!r}: not a kind of case of this frbfast ({', '.join(_BY_NAME)})")
    return kind.restore(spec)
