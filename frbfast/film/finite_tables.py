"""Loading, checking and packing the finite-length film table.

The table (built by :mod:`frbfast.builders.finite_tables`, shipped in ``tables/`` and installed as
``frbfast.tables``) spans an L/D range; a table a user builds for another range goes to the user
cache directory (``$FRBFAST_CACHE`` or ``~/.cache/frbfast``), which is searched after the shipped
one. Loading checks the kind, the builder version, the shapes against the recorded grid and the
SHA-256 content checksum; a missing or corrupted table, or a film whose L/D no table covers,
raises :class:`frbfast.film.tables.TableError` naming the command that builds one.

For a run each film gets a section of the table at its own L/D (:meth:`FiniteTable.section`): the
splines' node values (recovered from the stored coefficients) are interpolated in L/D by the cubic
not-a-knot interpolant, the force through its inverse (:func:`_values_at`), and the section holds
the tricubic B-spline coefficients of the result over (theta, a, v). The sections are appended to
the short table's packed array (:func:`pack`): the compiled kernel (:mod:`frbfast.film.finite_kernel`)
evaluates the finite film from its section (and the short table's min g for the peak).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from . import finite_format as ff
from . import finite_kernel, splines, table_kernel
from .tables import TableError

BUILD = "frbfast build-tables --film-model finite"


@dataclass(frozen=True)
class FiniteTable:
    """A loaded finite table: its grid, the B-spline coefficients and the store's metadata."""

    path: str
    grid: ff.FiniteGrid
    main_coef: np.ndarray  # (n_ld+2, n_theta+2, n_a+2, n_v+2, 6)
    aux_coef: np.ndarray  # (n_ld+2, n_theta+2, n_a+2, 3)
    attrs: dict
    main_values: np.ndarray  # (n_ld, n_theta, n_a, n_v, 6) the main spline's node values
    aux_values: np.ndarray  # (n_ld, n_theta, n_a, 3) the aux spline's node values

    def covers(self, length_ratio):
        return self.grid.ld_min <= length_ratio <= self.grid.ld_max

    def section(self, length_ratio):
        """The packed section of one film (:mod:`frbfast.film.finite_kernel` layout) at its L/D:
        the splines' node values interpolated to that L/D (:func:`_values_at`), then the cubic
        B-spline coefficients over (theta, a, v) of those values."""
        g = self.grid
        x = (length_ratio - g.ld_min) / (g.ld_max - g.ld_min) * (g.n_ld - 1)
        w = splines.node_weights(x, g.n_ld)
        main = splines.coefficients(_values_at(w, self.main_values, ff.MAIN_FORCE), axes=(0, 1, 2))
        aux = splines.coefficients(_values_at(w, self.aux_values, ff.AUX_FORCE), axes=(0, 1))
        _, th, _, _ = g.axes()
        head = np.zeros(finite_kernel.N_HEADER)
        x0 = math.log(th[0] + g.theta0)
        head[finite_kernel.H_NTH], head[finite_kernel.H_NA], head[finite_kernel.H_NV] = g.n_theta, g.n_a, g.n_v
        head[finite_kernel.H_X0TH] = x0
        head[finite_kernel.H_INV_HTH] = (g.n_theta - 1) / (math.log(th[-1] + g.theta0) - x0)
        head[finite_kernel.H_TH0] = g.theta0
        head[finite_kernel.H_THMIN] = th[0]
        head[finite_kernel.H_INV_HA] = (g.n_a - 1) / math.pi
        head[finite_kernel.H_VMAP : finite_kernel.H_VD + 1] = g.v_map_parameters()
        head[finite_kernel.H_PG], head[finite_kernel.H_PK], head[finite_kernel.H_PJ] = (ff.FORCE_POWER, ff.DRAG_POWER, ff.J_POWER)
        return np.concatenate([head, aux.ravel(), main.ravel()])

    @property
    def section_size(self):
        g = self.grid
        return finite_kernel.section_size(g.n_theta, g.n_a, g.n_v)


def integrals_at(section, eps, alpha, lam):
    """The five integrals of a table section (:meth:`FiniteTable.section`) at one film state, in the exact
    solver's order (G_n, G_t, J, K_n, K_t), and its lowest g (minus the peak pressure over P0): what a
    run's compiled kernel computes there, called from Python (table checks, studies)."""
    from . import exact

    out = np.empty(5)
    _, gmin = exact.integrals(eps, alpha, lam, out)  # the short film's min g, the kernel's fallback
    ca, sa = math.cos(alpha), math.sin(alpha)
    _, gmin_f = finite_kernel.integrals(section, 0, eps, alpha, ca, sa, lam, out, np.zeros((5, 3)), False, gmin)
    return out, gmin_f


_CACHE = {}


def shipped_path():
    try:
        return Path(str(resources.files("frbfast.tables").joinpath(ff.DEFAULT_NAME)))
    except ModuleNotFoundError:
        return Path(__file__).resolve().parents[2] / "tables" / ff.DEFAULT_NAME


def user_dir():
    """Where ``frbfast build-tables --film-model finite`` puts a table by default."""
    return Path(os.environ.get("FRBFAST_CACHE") or Path.home() / ".cache" / "frbfast")


def load(path):
    """Load (once per process) and check one finite table store."""
    p = Path(path)
    key = str(p.resolve())
    if key not in _CACHE:
        _CACHE[key] = _load(p)
    return _CACHE[key]


def _load(p):
    import zarr

    if not p.exists():
        raise TableError(f"finite film table {p} not found; build it with `{BUILD}`")
    try:
        g = zarr.open_group(str(p), mode="r")
        attrs = dict(g.attrs)
        arrays = {name: np.asarray(g[name][...]) for name in ff.STORE_DTYPE if name != "done"}
    except Exception as exc:  # a damaged store: say which and how to rebuild
        raise TableError(
            f"finite film table {p} cannot be read ({type(exc).__name__}: {exc}); rebuild it with `{BUILD}`"
        ) from None
    if attrs.get("kind") != "frbfast finite film table" or attrs.get("builder_version") not in ff.READS:
        older = attrs.get("kind") == "frbfast finite film table" and attrs.get("builder_version") == "1"
        raise TableError(
            f"{p} is not a finite film table of builder version {ff.BUILDER_VERSION}; "
            + (
                'it is version 1, whose nodes re-pack in seconds: `python -c "from frbfast.builders.'
                f"finite_tables import repack; repack('{p}', 'NEW_DIR')\"` (or rebuild it with `{BUILD}`)"
                if older
                else f"rebuild it with `{BUILD}`"
            )
        )
    grid = ff.grid_of(attrs)
    want = (grid.n_ld + 2, grid.n_theta + 2, grid.n_a + 2, grid.n_v + 2, ff.N_MAIN)
    if arrays["main_coef"].shape != want or arrays["aux_coef"].shape != want[:3] + (ff.N_AUX,):
        raise TableError(f"{p}: array shapes do not match the recorded grid; rebuild it with `{BUILD}`")
    if ff.checksum(arrays) != attrs.get("checksum_sha256"):
        raise TableError(f"{p}: content checksum mismatch (the table was changed or damaged); rebuild it with `{BUILD}`")
    # (a table of an older builder version, which did not record it, is read without this check)
    if (attrs.get("builder_version") == ff.BUILDER_VERSION or "grid_sha256" in attrs) and ff.grid_checksum(attrs) != attrs.get(
        "grid_sha256"
    ):
        raise TableError(
            f"{p}: its grid attributes do not match their checksum (the grid or v nodes were changed, "
            f"or the table predates the grid checksum); rebuild it with `{BUILD}`"
        )
    if "v_nodes" in attrs and not np.array_equal(np.asarray(attrs["v_nodes"], dtype=float), grid.axes()[3]):
        raise TableError(
            f"{p}: its v nodes (recorded when it was built) are not where this frbfast's v map puts "
            f"them; its values belong to other nodes. Rebuild it with `{BUILD}`"
        )
    return FiniteTable(
        path=str(p),
        grid=grid,
        main_coef=arrays["main_coef"],
        aux_coef=arrays["aux_coef"],
        attrs=attrs,
        main_values=splines.node_values(arrays["main_coef"], axes=(0, 1, 2, 3)),
        aux_values=splines.node_values(arrays["aux_coef"], axes=(0, 1, 2)),
    )


def _values_at(w, values, force):
    """sum_i w_i values[i] (the L/D interpolant, w its node weights) for every quantity but the
    force, whose two columns ``force`` (real and imaginary part of the scaled force F) are
    interpolated as 1 / F: F_f falls with L/D much as F_s / (1 + c (L/D)^2) does, so 1 / F is close
    to a quadratic in L/D and the cubic interpolant of 1 / F is far closer than that of F (measured
    over the shipped table's nodes, benchmarks/RESULTS.md, "Finite-length films": leaving out one
    L/D node, the 99th-percentile relative error of the force at the other nodes is 1.5e-3 through
    1 / F against 0.2 through F)."""
    out = np.tensordot(w, values, axes=(0, 0))
    i, j = force
    F = values[..., i] + 1j * values[..., j]
    F = 1.0 / np.tensordot(w, 1.0 / F, axes=(0, 0))
    out[..., i], out[..., j] = F.real, F.imag
    return out


def table_for(length_ratio, name="film"):
    """The first table (shipped, then the user cache's) whose L/D range holds ``length_ratio``."""
    tried = []
    for p in (shipped_path(), user_dir() / ff.DEFAULT_NAME):
        if not p.exists():
            continue
        t = load(p)
        if t.covers(length_ratio):
            return t
        tried.append(f"{p} (L/D {t.grid.ld_min:g} .. {t.grid.ld_max:g})")
    lo = max(0.05, round(0.8 * length_ratio, 2))
    hi = round(1.25 * length_ratio + 0.05, 2)
    raise TableError(
        f"{name}: L/D = {length_ratio:.6g} is outside every finite film table "
        f"({'; '.join(tried) or 'none found'}); build one that covers it with "
        f"`{BUILD} --grid ld_min={lo:g},ld_max={hi:g}` (it goes to {user_dir()})"
    )


def offsets(short_data_size, length_ratios, names):
    """Each film's section offset into the data part of a run's table (the array after the short
    table's meta): the sections follow the short table's data in the films' order."""
    out, at = [], short_data_size
    for ld, name in zip(length_ratios, names):
        out.append(at)
        at += table_for(ld, name).section_size
    return out


def pack(short_packed, length_ratios, names):
    """[short table | one section per film]: the array a run with finite films passes to compiled
    code, and each film's section offset (:func:`offsets`)."""
    sections = [table_for(ld, name).section(ld) for ld, name in zip(length_ratios, names)]
    return (np.concatenate([short_packed] + sections), offsets(short_packed.size - table_kernel.N_META, length_ratios, names))
