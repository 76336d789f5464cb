"""One short-bearing oil film, knowing nothing of rotors.

``evaluate`` is the public entry point; ``exact`` (closed forms and adaptive quadrature in the
Sommerfeld angle), ``quadrature`` (scipy truth from p(theta, z)), ``rectangle`` (the thesis's
n-point rule) and ``tables`` (the shipped look-up tables) are the methods behind it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import numba_cache  # noqa: F401  (numba's cache keyed on all of the package's source)
from .. import params as _params

from . import dispatch
from . import packing
from . import table_kernel

ATM = 101325.0  # Pa, default edge pressure and cavitation margin

__all__ = ["FilmResult", "evaluate", "pressure_field"]


@dataclass(frozen=True)
class FilmResult:
    """Outputs of one film (scalars, or arrays shaped like the broadcast state).

    fx, fy : N, pressure force on the inner body (the outer body gets the opposite)
    drag_x, drag_y : N, viscous traction force on the inner body
    torque_inner, torque_outer : N m, shear torque (+z) on the inner and on the outer body
    peak_pressure, min_pressure : Pa absolute
    eps : eccentricity ratio e / C;  V : squeeze-wedge speed (1/s);  lam : dp_c / P0;
    alpha : rad, angle of the squeeze-wedge velocity relative to the displacement
    formulation : the options used (wedge, shear, cavitation rule, method)
    """

    fx: np.ndarray
    fy: np.ndarray
    drag_x: np.ndarray
    drag_y: np.ndarray
    torque_inner: np.ndarray
    torque_outer: np.ndarray
    peak_pressure: np.ndarray
    min_pressure: np.ndarray
    eps: np.ndarray
    V: np.ndarray
    lam: np.ndarray
    alpha: np.ndarray
    formulation: dict

    @property
    def force(self):
        """Pressure-force magnitude (N)."""
        return np.hypot(self.fx, self.fy)


def _film_params(
    clearance,
    length,
    radius,
    viscosity,
    cavitation_margin,
    edge_pressure,
    wedge,
    shear,
    method,
    n_points,
    film_model="short",
    finite_offset=None,
    torque="full",
    seal_leakage=None,
):
    pa = _params.check_real("edge_pressure", edge_pressure, unit="Pa", lo=0.0, lo_open=False)
    dpc = _params.check_real("cavitation_margin", cavitation_margin, unit="Pa", lo=0.0, hi=pa, lo_open=False)
    opts = _params.FilmOptions(
        wedge=wedge, shear=shear, edge_pressure=pa, cavitation_margin=dpc, film_model=film_model, torque=torque
    )
    fp = packing.pack_film(
        clearance, length, radius, viscosity, opts, method, n_points, finite_offset=finite_offset, seal_leakage=seal_leakage
    )
    return fp, opts


def _state(clearance, dx, dy, vx, vy, w_inner, w_outer):
    arrs = []
    named = (("dx", dx), ("dy", dy), ("vx", vx), ("vy", vy), ("w_inner", w_inner), ("w_outer", w_outer))
    for name, v in named:
        a = np.asarray(v)
        if a.dtype.kind not in "iuf" or a.dtype == bool:
            raise _params.ParameterError(f"{name} = {v!r}: must be a number or an array of numbers")
        a = a.astype(float)
        if not np.all(np.isfinite(a)):
            raise _params.ParameterError(f"{name} = {v!r}: must be finite numbers")
        arrs.append(a)
    try:
        arrs = np.broadcast_arrays(*arrs)
    except ValueError:
        shapes = ", ".join(f"{n} {np.shape(v)}" for n, v in named)
        raise _params.ParameterError(
            f"dx, dy, vx, vy, w_inner, w_outer: shapes do not broadcast together ({shapes}); give scalars or arrays of one shape"
        ) from None
    eps = np.hypot(arrs[0], arrs[1]) / clearance
    if np.any(eps >= 1.0):
        raise _params.ParameterError(
            f"eccentricity ratio eps = hypot(dx, dy) / clearance = {eps.max():.6g}: allowed < 1 (the bodies would touch)"
        )
    return arrs


def _check_evaluation(method, film_model, table):
    """The evaluation method, the film model and the table of :func:`evaluate`: each allowed, and allowed
    together (ParameterError naming the parameter, the value and what is allowed)."""
    _params.check_choice("method", method, ("exact", "quadrature", "rectangle", "table"))
    _params.check_choice("film_model", film_model, _params.FILM_MODELS)
    if film_model == "finite" and method != "table":
        raise _params.ParameterError(
            f"method = {method!r} with film_model = 'finite': the finite film is "
            'evaluated from its table (method "table"); its reference solver is '
            "frbfast.builders.reynolds (film_outputs, solve)"
        )
    if film_model == "short_flux_continuous" and method != "rectangle":
        raise _params.ParameterError(
            f"method = {method!r} with film_model = 'short_flux_continuous': the "
            "flux-continuous short film is evaluated by the rectangle rule (method "
            '"rectangle"); its adaptive-quadrature reference is '
            "frbfast.builders.reynolds.short_flux_continuous"
        )
    if table is not None:
        from .tables import FilmTable

        if not isinstance(table, FilmTable):
            raise _params.ParameterError(
                f"table = {table!r}: expected a FilmTable (frbfast.film.tables.load(path)), not {type(table).__name__}"
            )
        if method != "table":
            raise _params.ParameterError(f'table given with method = {method!r}: a table serves method "table" only')


def evaluate(
    *,
    clearance,
    length,
    radius,
    viscosity,
    dx,
    dy,
    vx=0.0,
    vy=0.0,
    w_inner=0.0,
    w_outer=0.0,
    cavitation_margin=ATM,
    edge_pressure=ATM,
    wedge="mean",
    shear="cavitated",
    method="exact",
    n_points=100,
    table=None,
    film_model="short",
    torque="full",
    seal_leakage=None,
):
    """Evaluate one film (docs/frb-model.md sections 2-4; the finite-length film: section 9).

    Parameters
    ----------
    clearance, length, radius : float
        Radial clearance C, axial length L and mean radius R of the film (m).
    viscosity : float
        Dynamic viscosity mu (Pa s).
    dx, dy : float or array
        Inner body's centre relative to the outer body's (m); h = C + dx cos(theta) + dy sin(theta).
    vx, vy : float or array
        Its velocity relative to the outer body (m/s).
    w_inner, w_outer : float or array
        Surface speeds of the inner and outer body (rad/s).
    cavitation_margin : float
        dp_c = edge pressure - cavitation pressure (Pa); 0 is the thesis's literal rule.
    edge_pressure : float
        Absolute pressure at the film edges (Pa).
    wedge : {"mean", "thesis"}
        Wedge speed (w_inner + w_outer)/2 (physical) or (w_inner - w_outer)/2 (thesis eq. 2.3).
    shear : {"cavitated", "full_film"}
        No shear in the cavitated zone, or Petroff shear over the whole film.
    torque : {"full", "couette"}
        Torques with the pressure-gradient shear (physical), or the Couette shear only (the thesis's).
    method : {"exact", "quadrature", "rectangle", "table"}
        Closed form / Sommerfeld-angle quadrature, scipy truth from p(theta, z), the thesis's
        n-point rule, or the shipped look-up tables.
    n_points : int
        Samples of the rectangle rule.
    table : frbfast.film.tables.FilmTable, optional
        Short-film table to use with method="table" (default: the shipped one).
    film_model : {"short", "finite", "short_flux_continuous"}
        The short-bearing film, the finite-length film at L/D = length / (2 radius) from the
        finite table (method "table" only: what run-ups use; its reference solver, seconds per
        state, is :func:`frbfast.builders.reynolds.film_outputs`), or the short film with the
        flux-continuous axial profile, the Swift-Stieber film's short limit (method "rectangle" only).
    seal_leakage : float, optional
        End seals at z = +-L/2 (a sealed squeeze-film damper, docs/frb-model.md section 12): their leakage
        c_s (m^2/(Pa s)), the flow c_s (p - p_a) per metre of circumference through each; None: open ends.
        Short films, methods "exact", "quadrature" and "rectangle".

    Returns
    -------
    FilmResult
    """
    _check_evaluation(method, film_model, table)
    kmethod = "exact" if method == "quadrature" else method
    finite_table = film_model == "finite" and method == "table"
    fp, opts = _film_params(
        clearance,
        length,
        radius,
        viscosity,
        cavitation_margin,
        edge_pressure,
        wedge,
        shear,
        kmethod,
        n_points,
        film_model,
        finite_offset=0.0 if finite_table else None,
        torque=torque,  # offset: below
        seal_leakage=seal_leakage,
    )
    state = _state(fp[dispatch.P_C], dx, dy, vx, vy, w_inner, w_outer)
    shape = state[0].shape
    flat = [np.ascontiguousarray(a.ravel()) for a in state]
    motions = dispatch.FilmMotion(*flat)
    batch = dispatch.calls_for(dispatch.method_of(fp)).outputs_batch
    if finite_table:
        from . import finite_tables, tables

        short = (table if table is not None else tables.load()).packed
        tab, offsets = finite_tables.pack(short, [packing.film_length_ratio(fp)], ["film"])
        fp[dispatch.P_FOFF] = offsets[0]
        res = batch(fp, tab[: table_kernel.N_META], tab[table_kernel.N_META :], motions)
    elif method == "quadrature":
        from . import quadrature

        res = np.array([quadrature.film_outputs(fp, *[a[i] for a in flat]) for i in range(flat[0].size)])
        res = res.reshape(-1, dispatch.N_OUT)
        res[:, dispatch.O_V :] = batch(fp, dispatch.NO_TABLE, dispatch.NO_TABLE, motions)[:, dispatch.O_V :]
    elif method == "table":
        from . import tables

        tab = table if table is not None else tables.load()
        res = batch(fp, tab.meta, tab.data, motions)
    else:
        res = batch(fp, dispatch.NO_TABLE, dispatch.NO_TABLE, motions)
    cols = [res[:, k].reshape(shape) for k in range(dispatch.N_OUT)]
    if shape == ():
        cols = [float(c) for c in cols]
    form = opts.describe()
    form["method"] = method
    form["film_model"] = film_model
    return FilmResult(
        fx=cols[dispatch.O_FX],
        fy=cols[dispatch.O_FY],
        drag_x=cols[dispatch.O_DX],
        drag_y=cols[dispatch.O_DY],
        torque_inner=cols[dispatch.O_TIN],
        torque_outer=cols[dispatch.O_TOUT],
        peak_pressure=cols[dispatch.O_PMAX],
        min_pressure=cols[dispatch.O_PMIN],
        eps=cols[dispatch.O_EPS],
        V=cols[dispatch.O_V],
        lam=cols[dispatch.O_LAM],
        alpha=cols[dispatch.O_ALPHA],
        formulation=form,
    )


def pressure_field(
    theta,
    z,
    *,
    clearance,
    length,
    radius,
    viscosity,
    dx,
    dy,
    vx=0.0,
    vy=0.0,
    w_inner=0.0,
    w_outer=0.0,
    cavitation_margin=ATM,
    edge_pressure=ATM,
    wedge="mean",
    seal_leakage=None,
):
    """Absolute film pressure p(theta, z) (Pa) for plots; theta (rad) and z (m, |z| <= L/2) broadcast;
    ``seal_leakage`` as in :func:`evaluate`."""
    fp, _ = _film_params(
        clearance,
        length,
        radius,
        viscosity,
        cavitation_margin,
        edge_pressure,
        wedge,
        "cavitated",
        "exact",
        100,
        seal_leakage=seal_leakage,
    )
    state = _state(fp[dispatch.P_C], dx, dy, vx, vy, w_inner, w_outer)
    if any(np.ndim(a) for a in state):
        raise _params.ParameterError("pressure_field takes one state (scalars dx, dy, vx, vy, w_inner, w_outer)")
    from . import quadrature

    return quadrature.pressure_field(fp, *[float(a) for a in state], theta, z)
