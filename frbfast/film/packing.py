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
METHOD_CODES = {"exact": dispatch.METHOD_EXACT, "table": dispatch.METHOD_TABLE, "rectangle": dispatch.METHOD_RECTANGLE}
assert tuple(WEDGE_CODES) == params.WEDGES and tuple(SHEAR_CODES) == params.SHEARS and tuple(METHOD_CODES) == params.METHODS


def pack_film(clearance, length, radius, viscosity, options: params.FilmOptions, method="exact",
              n_points=100, name="film"):
    """Validated packed parameter vector of one film (layout of :mod:`frbfast.film.dispatch`).

    clearance C, length L and mean radius R of the film (m; the surfaces are at R -+ C/2),
    viscosity (Pa s), the formulation ``options``, the film ``method`` and the rectangle rule's
    ``n_points``; ``name`` prefixes the parameter names in error messages.
    """
    C = params.positive(f"{name}.clearance", clearance, "m")
    L = params.positive(f"{name}.length", length, "m")
    R = params.positive(f"{name}.radius", radius, "m")
    mu = params.positive(f"{name}.viscosity", viscosity, "Pa s")
    if C > 0.05 * R:
        raise params.ParameterError(f"{name}.clearance = {C!r} m: the thin-film model needs a clearance much "
                               f"smaller than the radius; allowed <= 0.05 * radius = {0.05 * R:g} m")
    params.check_choice("method", method, params.METHODS)
    n = params.check_int("n_points", n_points, lo=3)
    fp = np.zeros(dispatch.N_FILM_PARAMS)
    fp[dispatch.P_C], fp[dispatch.P_L], fp[dispatch.P_R], fp[dispatch.P_MU] = C, L, R, mu
    fp[dispatch.P_PA] = options.edge_pressure
    fp[dispatch.P_DPC] = options.cavitation_margin
    fp[dispatch.P_WEDGE] = WEDGE_CODES[options.wedge]
    fp[dispatch.P_SHEAR] = SHEAR_CODES[options.shear]
    fp[dispatch.P_METHOD] = METHOD_CODES[method]
    fp[dispatch.P_NRECT] = n
    return fp


def frb_films(geometry: params.FRBGeometry, options: params.FilmOptions, method="exact", n_points=100):
    """Packed parameters of the inner film (shaft in ring) and the outer film (ring in housing) of
    an FRB; each film's mean radius carries its force (docs/frb-model.md section 1)."""
    g = geometry
    inner = pack_film(g.C_inner, g.L_inner, g.R_shaft + 0.5 * g.C_inner, g.mu_inner, options, method, n_points,
                      name="inner")
    outer = pack_film(g.C_outer, g.L_outer, g.R_ring_outer + 0.5 * g.C_outer, g.mu_outer, options, method,
                      n_points, name="outer")
    return inner, outer
