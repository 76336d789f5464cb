"""Offline builder of the film look-up tables (zarr v3).

Evaluates the exact solver (:mod:`frbfast.film.exact`) on the grid of
:mod:`frbfast.film.table_kernel` and stores the cubic B-spline coefficients of

    aux (theta, a):     gamma_max, the Sommerfeld angle of max H = N D^2 (the cavitation onset)
    main (theta, a, w): T = (-s^5 G_n, -s^4 G_t, s J, K_n, -s K_t) at lambda = u lambda*

with log(theta + theta0) uniform for theta = arccos(eps) in [arccos(eps_top), pi/2], a = |alpha|
uniform on [0, pi], w = log(u) + kappa u uniform on [w(u_min), w(1)] (see the table kernel for
why), and the validity map: per (theta, a, w) cell, whether the table misses ``flag_tol`` (force
vector or J, relative) against the exact solver at three points of the cell's mid-plane in w;
the kernel uses the exact solver in such cells. The integrals do not depend on the viscosity, the cavitation margin, the
wedge option or the geometry, so one table serves every film; the "full_film" shear model uses
closed forms. Coefficients solve the interpolation conditions at the nodes with not-a-knot end
conditions on every axis (fourth difference of the coefficients zero next to each end).

Rebuilding with the same grid gives identical bytes (fixed work split, ordered gather, no dates).
"""

from __future__ import annotations

import json
import math
import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict
from pathlib import Path

import numpy as np

from frbfast.film.splines import coefficients as spline_coefficients
from frbfast.film.table_format import (
    BUILDER_VERSION,
    DEFAULT_NAME,
    QUANTITIES,
    STORE_DTYPE,  # noqa: F401
    Grid,
    checksum,
)


def _gamma_max_row(args):
    """gamma_max at every a for one theta (worker)."""
    from frbfast.film import shape

    th, a_nodes = args
    eps = math.cos(th)
    out = np.empty(a_nodes.size)
    for j, a in enumerate(a_nodes):
        # at a = 0 two maxima may tie (eps > 0.5): take the branch that is the maximum for a > 0
        gam, hval, _ = shape.stationary_points(eps, max(a, 1e-9))
        k = int(np.argmax(hval))
        out[j] = shape.wrap_angle(gam[k])
    return out


def _continuous_in_a(gm):
    """Unwrap gamma_max (first along theta at a = 0, then along a) so the table is smooth; it is
    only used through cos and sin."""
    gm = gm.copy()
    gm[:, 0] = np.unwrap(gm[:, 0])
    return np.unwrap(gm, axis=1)


def _main_row(args):
    """Raw gamma-form integrals at every (a, t) for one theta (worker)."""
    from frbfast.film import exact, shape

    th, a_nodes, u_nodes = args
    eps = math.cos(th)
    s = math.sqrt((1 - eps) * (1 + eps))
    out = np.empty(5)
    res = np.empty((a_nodes.size, u_nodes.size, 5))
    for j, a in enumerate(a_nodes):
        gmax, _ = shape.g_extremes(eps, a)
        for k, u in enumerate(u_nodes):
            lam = u * gmax if u < 1.0 else gmax
            exact.integrals(eps, a, lam, out)
            res[j, k] = (-out[0] * s**5, -out[1] * s**4, out[2] * s, out[3], -out[4] * s)
    return res


_FLAG_TABLE = None  # (meta, data) of the table being checked, inherited by forked workers


def _flag_row(args):
    """Validity map of one theta cell row: 1 where the table misses tol (worker)."""
    from frbfast.film import exact, shape, table_kernel

    i, th_nodes, a_nodes, u_mid, tol = args
    meta, data = _FLAG_TABLE
    na = a_nodes.size
    flags = np.zeros((na - 1, u_mid.size), dtype=np.uint8)
    ex = np.empty(5)
    tb = np.empty(5)
    for j in range(na - 1):
        for fx, fa in ((0.5, 0.5), (0.25, 0.75), (0.75, 0.25)):
            th = th_nodes[i] + fx * (th_nodes[i + 1] - th_nodes[i])
            a = a_nodes[j] + fa * (a_nodes[j + 1] - a_nodes[j])
            eps = math.cos(th)
            gmax, _ = shape.g_extremes(eps, a)
            for k, u in enumerate(u_mid):
                if flags[j, k] or u < 1e-9:
                    continue
                exact.integrals(eps, a, u * gmax, ex)
                table_kernel.integrals(meta, data, eps, a, u * gmax, tb)
                ef = math.hypot(tb[0] - ex[0], tb[1] - ex[1]) / math.hypot(ex[0], ex[1])
                ej = abs(tb[2] - ex[2]) / ex[2]
                if max(ef, ej) > tol:
                    flags[j, k] = 1
    return flags


def validity_map(grid, arrays, workers=None, progress=True):
    """(n_theta - 1, n_a - 1, n_w - 1) uint8: 1 where the table misses flag_tol."""
    global _FLAG_TABLE
    from frbfast.film import tables

    th, a, w, _ = grid.axes()
    trial = dict(arrays, validity=np.zeros((grid.n_theta - 1, grid.n_a - 1, grid.n_t - 1), np.uint8))
    t = tables.pack("<build>", grid, trial, {})
    _FLAG_TABLE = (t.meta, t.data)
    u_mid = grid.u_of_w(np.append(0.5 * (w[1:] + w[:-1]), grid.kappa))[:-1]
    jobs = [(i, th, a, u_mid, grid.flag_tol) for i in range(grid.n_theta - 1)]
    workers = workers or min(2, os.cpu_count() or 1)
    try:
        return np.array(_map(_flag_row, jobs, workers, "validity map" if progress else ""))
    finally:
        _FLAG_TABLE = None


def _map(fn, jobs, workers, progress):
    if workers <= 1:
        it = map(fn, jobs)
        return list(_progress(it, len(jobs), progress))
    with ProcessPoolExecutor(max_workers=workers) as ex:
        return list(_progress(ex.map(fn, jobs), len(jobs), progress))


def _progress(it, total, label):
    if not label:
        return it
    try:
        from tqdm import tqdm

        return tqdm(it, total=total, desc=label, unit="row")
    except ImportError:  # pragma: no cover
        return it


def compute(grid: Grid, workers=None, progress=True):
    """Node values and spline coefficients of the aux and main tables."""
    th, a, _, u = grid.axes()
    workers = workers or min(2, os.cpu_count() or 1)
    gm = np.array(_map(_gamma_max_row, [(x, a) for x in th], workers, "gamma_max" if progress else ""))
    gm = _continuous_in_a(gm)
    main = np.array(_map(_main_row, [(x, a, u) for x in th], workers, "film integrals" if progress else ""))
    arrays = {
        "gamma_max_coef": spline_coefficients(gm).astype(STORE_DTYPE["gamma_max_coef"]),
        "main_coef": spline_coefficients(main, axes=(0, 1, 2)).astype(STORE_DTYPE["main_coef"]),
    }
    arrays["validity"] = validity_map(grid, arrays, workers=workers, progress=progress)
    return arrays


def metadata(grid: Grid, arrays):
    from frbfast.film import exact, shape, table_kernel

    return {
        "kind": "frbfast film tables",
        "layout_version": table_kernel.LAYOUT_VERSION,
        "builder_version": BUILDER_VERSION,
        "solver": {"module": "frbfast.film.exact", "quad_tol": exact.QUAD_TOL, "n_samples": shape.N_SAMPLES},
        "grid": asdict(grid),
        "axes": {
            "theta": "arccos(eps), uniform",
            "a": "|alpha| (rad), uniform on [0, pi]",
            "w": "log(u) + kappa u, u = lambda / lambda*, uniform on [w(u_min), kappa]",
        },
        "quantities": QUANTITIES,
        "scaling": "s = sqrt(1 - eps^2); G_n = -T0 / s^5, G_t = -T1 / s^4 (odd in alpha), J = T2 / s, "
        "K_n = T3 (odd in alpha), K_t = -T4 / s",
        "interpolant": "uniform cubic B-spline, not-a-knot ends, C2",
        "validity_map": "per (theta, a, w) cell 1 where the table misses flag_tol (force vector or J, "
        "relative) against the exact solver at three points of the cell; the kernel uses "
        "the exact solver there",
        "options": {
            "cavitation": "short-bearing film, cavitated band |zeta| < sqrt(1 - lambda/g), no shear "
            "in it; valid for every cavitation margin (the lambda axis, lambda = 0 "
            "from the closed form) and both wedge options",
            "shear": "cavitated (tabulated); full_film uses closed forms",
        },
        "checksum_sha256": checksum(arrays),
    }


def write_store(path, arrays, dtypes, attrs):
    """A zarr v3 store of ``arrays`` (each one chunk, in its dtype from ``dtypes``) and ``attrs``."""
    import zarr

    g = zarr.open_group(str(path), mode="w", zarr_format=3)
    for name, arr in sorted(arrays.items()):
        z = g.create_array(name, shape=arr.shape, dtype=dtypes[name], chunks=arr.shape)
        z[...] = arr
    g.attrs.update(json.loads(json.dumps(attrs)))
    return path


def write(path, grid: Grid, arrays):
    """Write the zarr v3 store (coefficients as float64, node values for --check)."""
    return write_store(path, arrays, STORE_DTYPE, metadata(grid, arrays))


def build(out_dir, grid: Grid | None = None, workers=None, progress=True):
    """Build the tables into ``out_dir/film_tables.zarr``; returns the store path."""
    grid = grid or Grid()
    os.makedirs(out_dir, exist_ok=True)
    arrays = compute(grid, workers=workers, progress=progress)
    return write(Path(out_dir) / DEFAULT_NAME, grid, arrays)
