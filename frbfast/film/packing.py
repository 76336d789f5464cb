"""The packed parameter vector of a film: what the compiled kernels read (layout in
:mod:`frbfast.film.dispatch`), built from validated SI parameters and the formulation's names.

``pack_film`` packs one film; ``frb_films`` the inner film (shaft in ring) and the outer film (ring
in housing) of a floating ring bearing. The formulation's names (``wedge``, ``shear``, film
``method``) are those of :mod:`frbfast.params`; their integer codes live here and in the kernel.
"""

from __future__ import annotations

import numpy as np

from .. import params
from . import dispatch

WEDGE_CODES = {"mean": dispatch.WEDGE_MEAN, "thesis": dispatch.WEDGE_THESIS}
SHEAR_CODES = {"cavitated": dispatch.SHEAR_CAVITATED, "full_film": dispatch.SHEAR_FULL}
TORQUE_CODES = {"full": dispatch.TORQUE_FULL, "couette": dispatch.TORQUE_COUETTE}
METHOD_CODES = {"exact": dispatch.METHOD_EXACT, "table": dispatch.METHOD_TABLE, "rectangle": dispatch.METHOD_RECTANGLE}
assert tuple(WEDGE_CODES) == params.WEDGES and tuple(SHEAR_CODES) == params.SHEARS and tuple(METHOD_CODES) == params.METHODS
assert tuple(TORQUE_CODES) == params.TORQUES


def method_code(options: params.FilmOptions, method):
    """The METHOD_* code (:mod:`frbfast.film.dispatch`) of films of the film model in ``options``
    evaluated by ``method``: what :func:`pack_film` packs and what the compiled film functions take
    as their compile-time ``method``."""
    if options.film_model == "short_flux_continuous":
        return dispatch.METHOD_RECTANGLE_FC
    if options.film_model == "finite":
        return dispatch.METHOD_FINITE
    return METHOD_CODES[method]


def pack_film(
    clearance,
    length,
    radius,
    viscosity,
    options: params.FilmOptions,
    method="exact",
    n_points=100,
    name="film",
    finite_offset=None,
    seal_leakage=None,
):
    """Validated packed parameter vector of one film (layout of :mod:`frbfast.film.dispatch`).

    clearance C, length L and mean radius R of the film (m; the surfaces are at R -+ C/2),
    viscosity (Pa s), the formulation ``options``, the film ``method`` and the rectangle rule's
    ``n_points``; ``name`` prefixes the parameter names in error messages. A finite film
    (options.film_model "finite", method "table") reads its section of the run's table at
    ``finite_offset`` (:func:`finite_offsets`). ``seal_leakage``: None (open ends) or the leakage c_s
    (m^2/(Pa s)) of the film's end seals (:mod:`frbfast.film.sealed`).
    """
    C = params.positive(f"{name}.clearance", clearance, "m")
    L = params.positive(f"{name}.length", length, "m")
    R = params.positive(f"{name}.radius", radius, "m")
    mu = params.positive(f"{name}.viscosity", viscosity, "Pa s")
    if C > 0.05 * R:
        raise params.ParameterError(
            f"{name}.clearance = {C!r} m: the thin-film model needs a clearance much "
            f"smaller than the radius; allowed <= 0.05 * radius = {0.05 * R:g} m"
        )
    params.check_choice("method", method, params.METHODS)
    n = params.check_int("n_points", n_points, lo=3)
    fp = np.zeros(dispatch.N_FILM_PARAMS)
    fp[dispatch.P_C], fp[dispatch.P_L], fp[dispatch.P_R], fp[dispatch.P_MU] = C, L, R, mu
    fp[dispatch.P_PA] = options.edge_pressure
    fp[dispatch.P_DPC] = options.cavitation_margin
    fp[dispatch.P_WEDGE] = WEDGE_CODES[options.wedge]
    fp[dispatch.P_SHEAR] = SHEAR_CODES[options.shear]
    fp[dispatch.P_NRECT] = n
    fp[dispatch.P_FOFF] = -1.0
    fp[dispatch.P_TORQUE] = TORQUE_CODES[options.torque]
    if seal_leakage is not None:
        fp[dispatch.P_SEAL] = 1.0 / params.positive(f"{name}.seal_leakage", seal_leakage, "m^2/(Pa s)")
        if options.film_model != "short" or method not in ("exact", "rectangle"):
            raise params.ParameterError(
                f"{name}.seal_leakage = {seal_leakage!r} m^2/(Pa s): sealed ends need a short "
                'film (film_model "short") evaluated by method "exact" or "rectangle"'
            )
    if options.film_model != "short":
        params.check_film_model(options, method)
    fp[dispatch.P_METHOD] = method_code(options, method)
    if options.film_model == "finite":
        if finite_offset is None:
            raise ValueError(f"{name}: a finite film needs its table section's offset (finite_offsets)")
        fp[dispatch.P_FOFF] = finite_offset
    return fp


def frb_films(
    geometry: params.FRBGeometry, options: params.FilmOptions, method="exact", n_points=100, finite_offsets=(None, None)
):
    """Packed parameters of the inner film (shaft in ring) and the outer film (ring in housing) of
    an FRB; each film's mean radius carries its force (docs/frb-model.md section 1)."""
    g = geometry
    inner = pack_film(
        g.C_inner,
        g.L_inner,
        g.R_shaft + 0.5 * g.C_inner,
        g.mu_inner,
        options,
        method,
        n_points,
        name="inner",
        finite_offset=finite_offsets[0],
    )
    outer = pack_film(
        g.C_outer,
        g.L_outer,
        g.R_ring_outer + 0.5 * g.C_outer,
        g.mu_outer,
        options,
        method,
        n_points,
        name="outer",
        finite_offset=finite_offsets[1],
        seal_leakage=options.outer_seal_leakage,
    )
    return inner, outer


def length_ratios(geometry: params.FRBGeometry):
    """L/D of the inner and the outer film, D = 2 R with R the film's mean radius."""
    g = geometry
    return (g.L_inner / (2.0 * g.R_shaft + g.C_inner), g.L_outer / (2.0 * g.R_ring_outer + g.C_outer))


def film_length_ratio(fp):
    """L/D of a packed film, D = 2 R with R its mean radius."""
    return fp[dispatch.P_L] / (2.0 * fp[dispatch.P_R])


def _films(geometries):
    """Every film's L/D and name, FRB by FRB (inner, then outer): the order of the finite sections."""
    many = len(geometries) > 1
    names = [f"{'FRB %d ' % (k + 1) if many else ''}{side} film" for k in range(len(geometries)) for side in ("inner", "outer")]
    return [x for g in geometries for x in length_ratios(g)], names


def finite_offsets(geometries, options: params.FilmOptions, method):
    """Each FRB's (inner, outer) finite-table section offsets in the run's table array
    (:func:`run_tables`), or (None, None) where the films are short."""
    if options.film_model != "finite" or method != "table":
        return [(None, None)] * len(geometries)
    from . import finite_tables, tables

    offs = [float(o) for o in finite_tables.offsets(tables.load().data.size, *_films(geometries))]
    return list(zip(offs[0::2], offs[1::2]))


def run_tables(geometries, options: params.FilmOptions, method, accept_inaccurate=False):
    """The table array a run passes to compiled code: the short table (a placeholder for the exact
    and rectangle methods) and, for finite films, every film's finite section after it, at the
    offsets :func:`finite_offsets` gives."""
    from . import table_kernel

    if method != "table":
        return np.zeros(table_kernel.N_META + 1)
    from . import tables

    short = tables.load(accept_inaccurate=accept_inaccurate).packed
    if options.film_model != "finite":
        return short
    from . import finite_tables

    return finite_tables.pack(short, *_films(geometries))[0]
