"""Offline builder of the finite-length film table (zarr v3), on Dask.

For every node (L/D, theta, a, v) of :class:`frbfast.film.finite_format.FiniteGrid` it solves the
finite film (:func:`frbfast.builders.reynolds.solve`) and stores its integrals as ratios to the short
film's (:func:`frbfast.film.exact.integrals`) at the same (eps, alpha, lambda):

    main (L/D, theta, a, v):  R_G = G_f / G_s,  R_J = J_f / J_s,  R_K = K_f / K_s,  R_peak = peak_f / peak_s
    aux  (L/D, theta, a):     log lambda*_f,  R_G_full = G_f / G_s without cavitation

with G = G_n + i G_t and K = K_n + i K_t complex, lambda = v^2 lambda*_f, and lambda*_f = -min pi of
the uncavitated finite film (its cavitation onset: for lambda >= lambda*_f the finite film is full and
its integrals are those of the uncavitated solution, which is also what the v = 1 nodes hold, so
the table is continuous across the onset). The forces, the onset and the peak are
Richardson-extrapolated from the solver's grid and its half; the shear integrals (J, K) are the
solver's grid's own (their discrete free boundary converges irregularly: extrapolation does not
help them). The Richardson estimate of the force error is stored per node.

Work is split into (L/D, theta) rows, each one Dask task (an embedded LocalCluster by default, a
cluster at an address with ``scheduler``); each finished row is written at once to a work store
beside the table, so an interrupted build resumes where it stopped. The finished table holds the
not-a-knot cubic B-spline coefficients over all axes (of the forces, J and the drags as the finite
film's own values scaled by s^4, s and s, the peak as its ratio: :func:`spline_values`, docs/frb-model.md
section 9),
the node values and a SHA-256 checksum; rebuilding with the same grid gives the same bytes.
"""

from __future__ import annotations

import contextlib
import math
import os
import shutil
from dataclasses import asdict
from pathlib import Path

import numpy as np

from frbfast.film.finite_format import (
    AUX,
    AUX_SPLINE,
    BUILDER_VERSION,
    DEFAULT_NAME,
    DRAG_POWER,
    FORCE_POWER,
    grid_checksum,
    J_POWER,
    MAIN,
    MAIN_SPLINE,
    N_AUX,
    N_MAIN,
    STORE_DTYPE,
    FiniteGrid,
    checksum,
    grid_of,
)

WORK_SUFFIX = ".work.zarr"
V_MAP_TEXT = {
    "asinh": "nodes uniform in y = [asinh(v / c0) + asinh((v - 1) / c1) + asinh(1 / c1)] / "
    "[asinh(1 / c0) + asinh(1 / c1)], c0 = grid.v_end0, c1 = grid.v_end1",
    "quadratic": "nodes uniform in y, v = c y + (1 - c) y^2, c = grid.v_slope0",
}


def _richardson(fine, coarse):
    return fine + (fine - coarse) / 3.0


def _complex(I, k0, k1):
    return complex(I[k0], I[k1])


def finite_integrals(sf, sc):
    """What the table holds of one state, from its solutions on the solver grid (sf) and its half (sc):
    the force G = G_n + i G_t and the peak Richardson-extrapolated, J and K = K_n + i K_t from sf, and
    the Richardson estimate of the force's relative error."""
    gf, gc = _complex(sf.integrals, 0, 1), _complex(sc.integrals, 0, 1)
    g = _richardson(gf, gc)
    return g, sf.J, _complex(sf.integrals, 3, 4), _richardson(sf.peak, sc.peak), abs(gf - gc) / 3.0 / abs(g)


def row(grid: FiniteGrid, i_ld: int, i_theta: int):
    """Node values of one (L/D, theta) row: main (n_a, n_v, 6), aux (n_a, 3), Richardson force error
    (n_a, n_v) relative. A worker's task."""
    from frbfast.builders import reynolds
    from frbfast.film import exact

    ld_nodes, th_nodes, a_nodes, v_nodes = grid.axes()
    ld, eps = float(ld_nodes[i_ld]), math.cos(float(th_nodes[i_theta]))
    fine_grid = reynolds.Grid(grid.n_psi, grid.n_zeta)
    coarse_grid = reynolds.Grid(grid.n_psi // 2, grid.n_zeta // 2)
    main = np.empty((a_nodes.size, v_nodes.size, N_MAIN))
    aux = np.empty((a_nodes.size, N_AUX))
    rich = np.empty((a_nodes.size, v_nodes.size))
    short = np.empty(5)
    for j, a in enumerate(a_nodes):
        a = float(a)
        uf = reynolds.solve(eps, a, math.inf, ld, fine_grid)
        uc = reynolds.solve(eps, a, math.inf, ld, coarse_grid)
        onset = _richardson(-uf.pressure.min(), -uc.pressure.min())
        exact.full_film(eps, a, short)
        g_full = _richardson(_complex(uf.integrals, 0, 1), _complex(uc.integrals, 0, 1))
        r_full = g_full / _complex(short, 0, 1)
        aux[j] = (math.log(onset), r_full.real, r_full.imag)
        for k in range(v_nodes.size - 1, -1, -1):  # from the onset down: the cavitated set grows
            lam = float(v_nodes[k]) ** 2 * onset
            if k == v_nodes.size - 1:  # at the onset the film is full: its own solution
                sf, sc = uf, uc  # (continuous with the full-film branch above it)
            else:  # warm starts (the same solutions, fewer active-set steps): the half grid from
                sc = reynolds.solve(eps, a, lam, ld, coarse_grid, warm=sc)  # the last v's, the grid
                sf = reynolds.solve(eps, a, lam, ld, fine_grid, warm=sc)  # from the half grid's
            g, J, K, peak, rich[j, k] = finite_integrals(sf, sc)
            _, gmin = exact.integrals(eps, a, lam, short)
            rg = g / _complex(short, 0, 1)
            rk = K / _complex(short, 3, 4)
            main[j, k] = (rg.real, rg.imag, J / short[2], rk.real, rk.imag, peak / -gmin)
    return main, aux, rich


def _open_work(path, grid):
    import zarr

    shape_row = (grid.n_ld, grid.n_theta)
    if path.exists():
        g = zarr.open_group(str(path), mode="r+")
        if g.attrs.get("grid") == asdict(grid) and g.attrs.get("builder_version") == BUILDER_VERSION:
            return g
        shutil.rmtree(path)  # another grid or builder: start again
    g = zarr.open_group(str(path), mode="w", zarr_format=3)
    g.attrs.update({"grid": asdict(grid), "builder_version": BUILDER_VERSION})
    na, nv = grid.n_a, grid.n_v
    g.create_array(
        "main_nodes", shape=shape_row + (na, nv, N_MAIN), dtype="float64", chunks=(1, 1, na, nv, N_MAIN), fill_value=np.nan
    )
    g.create_array("aux_nodes", shape=shape_row + (na, N_AUX), dtype="float64", chunks=(1, 1, na, N_AUX), fill_value=np.nan)
    g.create_array("richardson_force", shape=shape_row + (na, nv), dtype="float64", chunks=(1, 1, na, nv), fill_value=np.nan)
    g.create_array("done", shape=shape_row, dtype="uint8", chunks=shape_row, fill_value=0)
    return g


def _store_row(work, i, k, result):
    main, aux, rich = result
    work["main_nodes"][i, k] = main
    work["aux_nodes"][i, k] = aux
    work["richardson_force"][i, k] = rich
    done = work["done"][...]  # the flag last, after the row's values
    done[i, k] = 1
    work["done"][...] = done


class WorkStoreBusy(RuntimeError):
    """Another build is writing the work store."""


@contextlib.contextmanager
def _locked(work_path):
    """Hold ``<work store>.lock`` (this process's id in it) while a build writes the store: a second
    build of the same store is refused while the first's process lives; the lock of a process that
    is gone (a build killed hard) is taken over."""
    lock = Path(str(work_path) + ".lock")
    lock.parent.mkdir(parents=True, exist_ok=True)
    for _ in range(2):
        try:
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
            break
        except FileExistsError:
            pid = _lock_owner(lock)
            if pid is not None and _alive(pid):
                raise WorkStoreBusy(
                    f"work store {str(work_path)!r}: another build (process {pid}) is writing it; "
                    f"wait for it to finish or stop it (its lock: {str(lock)!r})"
                ) from None
            lock.unlink(missing_ok=True)  # stale: its process is gone
    else:
        raise WorkStoreBusy(f"work store {str(work_path)!r}: could not take its lock {str(lock)!r}")
    with os.fdopen(fd, "w") as f:
        f.write(str(os.getpid()))
    try:
        yield
    finally:
        lock.unlink(missing_ok=True)


def _lock_owner(lock):
    try:
        return int(lock.read_text().strip())
    except (OSError, ValueError):
        return None


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


# the grid fields that place a row's (a, v) nodes and its solver grids: a row is another table's row
# only where these are the same and its (L/D, theta) node is the same number
ROW_FIELDS = ("n_a", "n_v", "v_map", "v_end0", "v_end1", "v_slope0", "n_psi", "n_zeta")


def shared_rows(grid: FiniteGrid, src_attrs):
    """{(i, k): (i_src, k_src)}: the rows (L/D node i, theta node k) of ``grid`` that a table of the same
    builder version with the metadata ``src_attrs`` holds already, solved at the very same node (the
    same floating-point L/D and theta, the same a and v nodes and solver grids: its values are what
    :func:`row` would compute, bit for bit). Empty for another builder version. A grid that halves a
    table's L/D or theta spacing over the same range shares every second row with it."""
    if src_attrs.get("builder_version") != BUILDER_VERSION:
        return {}
    src = grid_of(src_attrs)
    if any(getattr(src, f) != getattr(grid, f) for f in ROW_FIELDS):  # these place the a and v nodes
        return {}
    ld_s, th_s, _, _ = src.axes()
    ld_n, th_n, _, _ = grid.axes()
    at_ld = {float(x): i for i, x in enumerate(ld_s)}
    at_th = {float(x): k for k, x in enumerate(th_s)}
    return {
        (i, k): (at_ld[float(x)], at_th[float(y)])
        for i, x in enumerate(ld_n)
        for k, y in enumerate(th_n)
        if float(x) in at_ld and float(y) in at_th
    }


def reuse(work, grid: FiniteGrid, src):
    """Copy into the work store every row not yet done that the table store ``src`` holds at the same
    node (:func:`shared_rows`): those rows are not solved again. Returns how many were copied."""
    import zarr

    g = zarr.open_group(str(src), mode="r")
    pairs = shared_rows(grid, dict(g.attrs))
    done = work["done"][...]
    todo = {ik: s for ik, s in pairs.items() if not done[ik]}
    if todo:
        main, aux, rich = (np.asarray(g[k][...]) for k in ("main_nodes", "aux_nodes", "richardson_force"))
        for (i, k), (i_s, k_s) in todo.items():
            _store_row(work, i, k, (main[i_s, k_s], aux[i_s, k_s], rich[i_s, k_s]))
    return len(todo)


def compute(grid: FiniteGrid, work_path, scheduler=None, n_workers=2, progress=True, reuse_from=None):
    """Every row not yet in the work store, on Dask (the store locked meanwhile: :func:`_locked`), after
    copying those that the table store ``reuse_from`` (if given) holds at the same nodes (:func:`reuse`);
    returns the work group."""
    with _locked(work_path):
        return _compute(grid, work_path, scheduler, n_workers, progress, reuse_from)


def _compute(grid, work_path, scheduler, n_workers, progress, reuse_from=None):
    work = _open_work(Path(work_path), grid)
    if reuse_from is not None:
        reuse(work, grid, reuse_from)
    done = work["done"][...]
    pending = [(i, k) for i in range(grid.n_ld) for k in range(grid.n_theta) if not done[i, k]]
    if pending:
        from dask.distributed import as_completed
        from frbfast import cluster

        bar = progress_bar(len(pending), grid.n_ld * grid.n_theta - len(pending), progress)
        try:
            with cluster.client(scheduler, min(n_workers, len(pending))) as client:
                futs = {
                    client.submit(row, grid, i, k, key=f"frbfast-finite-{i}-{k}", pure=False, retries=1): (i, k)
                    for i, k in pending
                }
                for fut, result in as_completed(futs, with_results=True):
                    i, k = futs[fut]
                    _store_row(work, i, k, result)
                    if bar is not None:
                        bar.update(1)
        finally:
            if bar is not None:
                bar.close()
    return work


def progress_bar(total, initial, progress):
    if not progress:
        return None
    from tqdm import tqdm

    return tqdm(total=total + initial, initial=initial, desc="finite film rows", unit="row")


def spline_values(grid: FiniteGrid, main, aux, force_power=FORCE_POWER, drag_power=DRAG_POWER, j_power=J_POWER):
    """What the splines interpolate (finite_format.MAIN_SPLINE, AUX_SPLINE) from the node values: the
    force, J and drag ratios times the short film's values at each node's state, scaled by s^power."""
    from frbfast.film import exact

    _, th_nodes, a_nodes, v_nodes = grid.axes()
    m, x = main.copy(), aux.copy()
    short = np.empty(5)
    for j, th in enumerate(th_nodes):
        eps = math.cos(float(th))
        s = math.sqrt((1.0 - eps) * (1.0 + eps))
        for k, a in enumerate(a_nodes):
            exact.full_film(eps, float(a), short)
            for i in range(grid.n_ld):
                g = complex(aux[i, j, k, 1], aux[i, j, k, 2]) * _complex(short, 0, 1) * s**force_power
                x[i, j, k, 1], x[i, j, k, 2] = g.real, g.imag
            for i in range(grid.n_ld):
                onset = math.exp(aux[i, j, k, 0])
                for n, v in enumerate(v_nodes):
                    exact.integrals(eps, float(a), float(v) ** 2 * onset, short)
                    g = complex(main[i, j, k, n, 0], main[i, j, k, n, 1]) * _complex(short, 0, 1) * s**force_power
                    d = complex(main[i, j, k, n, 3], main[i, j, k, n, 4]) * _complex(short, 3, 4) * s**drag_power
                    m[i, j, k, n, 0], m[i, j, k, n, 1], m[i, j, k, n, 3], m[i, j, k, n, 4] = g.real, g.imag, d.real, d.imag
                    m[i, j, k, n, 2] = main[i, j, k, n, 2] * short[2] * s**j_power
    return m, x


def arrays_from(work, grid: FiniteGrid):
    """The table's arrays from a complete work store: spline coefficients and node values."""
    from frbfast.film.splines import coefficients as spline_coefficients

    main = work["main_nodes"][...]
    aux = work["aux_nodes"][...]
    m, x = spline_values(grid, main, aux)
    return {
        "main_coef": spline_coefficients(m, axes=(0, 1, 2, 3)),
        "aux_coef": spline_coefficients(x, axes=(0, 1, 2)),
        "main_nodes": main,
        "aux_nodes": aux,
        "richardson_force": work["richardson_force"][...],
    }


def metadata(grid: FiniteGrid, arrays):
    meta = {
        "kind": "frbfast finite film table",
        "builder_version": BUILDER_VERSION,
        "solver": {
            "module": "frbfast.builders.reynolds",
            "grid": [grid.n_psi, grid.n_zeta],
            "richardson_against": [grid.n_psi // 2, grid.n_zeta // 2],
        },
        "grid": asdict(grid),
        "axes": {
            "length_ratio": "L/D, uniform",
            "theta": "arccos(eps), log(theta + theta0) uniform",
            "a": "|alpha| (rad), uniform on [0, pi]",
            "v": "sqrt(lambda / lambda*_f) on [0, 1], " + V_MAP_TEXT[grid.v_map],
        },
        "v_nodes": [float(v) for v in grid.axes()[3]],  # the loader checks its map puts them here, bit for bit
        "main_nodes": MAIN,
        "aux_nodes": AUX,
        "main_coef": MAIN_SPLINE,
        "aux_coef": AUX_SPLINE,
        "force_power": FORCE_POWER,
        "drag_power": DRAG_POWER,
        "j_power": J_POWER,
        "interpolant": "cubic B-spline uniform in each axis's node coordinate (L/D, log(theta + theta0), a, y), not-a-knot ends",
        "largest_richardson_force_error": float(np.nanmax(arrays["richardson_force"])),
        "checksum_sha256": checksum(arrays),
    }
    meta["grid_sha256"] = grid_checksum(meta)
    return meta


def write(path, grid, arrays):
    from frbfast.builders.film_tables import write_store

    return write_store(path, arrays, STORE_DTYPE, metadata(grid, arrays))


def build(out_dir, grid: FiniteGrid | None = None, scheduler=None, n_workers=2, progress=True, reuse_from=None):
    """Build (or resume) the finite table into ``out_dir/finite_film_tables.zarr``, copying the rows that
    the table store ``reuse_from`` holds at the same nodes (:func:`reuse`); returns its path."""
    grid = grid or FiniteGrid()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    work_path = out / (DEFAULT_NAME + WORK_SUFFIX)
    work = compute(grid, work_path, scheduler=scheduler, n_workers=n_workers, progress=progress, reuse_from=reuse_from)
    path = write(out / DEFAULT_NAME, grid, arrays_from(work, grid))
    shutil.rmtree(work_path)
    return path


def repack(src, out_dir):
    """A table in this builder version's format from the node values of an existing table store
    ``src`` (any builder version with the same nodes: the finite solves are not repeated, only the
    spline values and coefficients recomputed); returns the new store's path in ``out_dir``."""
    import zarr

    g = zarr.open_group(str(src), mode="r")
    grid = grid_of(dict(g.attrs))
    nodes = {k: np.asarray(g[k][...]) for k in ("main_nodes", "aux_nodes", "richardson_force")}
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return write(out / DEFAULT_NAME, grid, arrays_from(nodes, grid))
