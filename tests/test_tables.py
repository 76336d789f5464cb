"""The shipped film tables against the exact solver: values, derivatives, seams, fallbacks,
and the store's integrity checks."""

import math
import shutil

import numpy as np
import pytest

from frbfast import film
from frbfast.builders import film_tables
from frbfast.film import exact, shape, table_kernel, tables


@pytest.fixture(scope="module")
def table():
    return tables.load()


def _table_and_exact(table, eps, alpha, lam):
    a, b = np.empty(5), np.empty(5)
    table_kernel.integrals(table.meta, table.data, eps, alpha, lam, a)
    exact.integrals(eps, alpha, lam, b)
    return a, b


def _rel(a, b):
    ef = math.hypot(a[0] - b[0], a[1] - b[1]) / math.hypot(b[0], b[1])
    ej = abs(a[2] - b[2]) / b[2]
    return ef, ej


def test_random_off_grid_points(table):
    eps, alpha, u = tables.sample_states(3000, seed=11, eps_max=0.99)
    ef, ej = tables.errors(table, eps, alpha, u)
    assert np.quantile(ef, 0.999) < 1e-5 and np.quantile(ej, 0.999) < 1e-5
    assert ef.max() < 1e-4 and ej.max() < 1e-4


def test_near_the_top_of_the_table(table):
    eps, alpha, u = tables.sample_states(1000, seed=12, eps_min=0.99, eps_max=table.eps_top)
    ef, ej = tables.errors(table, eps, alpha, u)
    assert ef.max() < 1e-4 and ej.max() < 1e-4


def test_near_lambda_zero(table):
    rng = np.random.default_rng(13)
    for _ in range(200):
        eps, alpha = rng.uniform(0, 0.99), rng.uniform(-math.pi, math.pi)
        gmax, _ = shape.g_extremes(eps, alpha)
        u = 10 ** rng.uniform(-16, -6)  # includes u below the table's u_min
        ef, ej = _rel(*_table_and_exact(table, eps, alpha, u * gmax))
        assert ef < 1e-5 and ej < 1e-5
    # lambda = 0 is the closed form itself
    a, b = _table_and_exact(table, 0.7, 1.1, 0.0)
    assert np.array_equal(a, b)


def test_alpha_seam_is_continuous(table):
    for eps, u in [(0.3, 1e-3), (0.9, 0.2), (0.98, 1e-5)]:
        gmax, _ = shape.g_extremes(eps, math.pi)
        lo, hi = np.empty(5), np.empty(5)
        table_kernel.integrals(table.meta, table.data, eps, math.pi - 1e-12, u * gmax, lo)
        table_kernel.integrals(table.meta, table.data, eps, -math.pi + 1e-12, u * gmax, hi)
        assert np.allclose(lo, hi, rtol=1e-9, atol=1e-9 * abs(lo).max())
        # and across alpha = 0 (the symmetry fold of the table)
        table_kernel.integrals(table.meta, table.data, eps, 1e-12, u * gmax, lo)
        table_kernel.integrals(table.meta, table.data, eps, -1e-12, u * gmax, hi)
        assert np.allclose(lo * [1, -1, 1, -1, 1], hi, rtol=1e-9, atol=1e-9 * abs(lo).max())


def test_onset_and_peak_factors_are_exact_to_second_order(table):
    """lambda* = H(gamma_max~) / s^6 with the interpolated angle gamma_max~: H is stationary
    there, so its error is second order in the angle's (measured ~1e-9); the table itself needs
    only << 1e-5."""
    rng = np.random.default_rng(14)
    out = np.empty(5)
    for _ in range(300):
        eps, alpha = rng.uniform(0, table.eps_top), rng.uniform(-math.pi, math.pi)
        gmax, gmin = shape.g_extremes(eps, alpha)
        tmax, tmin = table_kernel.integrals(table.meta, table.data, eps, alpha, 0.0, out)
        assert abs(tmax / gmax - 1) < 1e-7 and abs(tmin / gmin - 1) < 1e-7


def test_derivatives_match_finite_differences_of_exact(table):
    """d/d(eps, alpha, lambda) against central differences of the exact solver, to 0.1 % of the
    natural scale of each derivative: max(|dQ/dx|, |Q| / x_scale) with x_scale = 1 - eps, 1 rad
    and lambda (so the lambda derivative is checked as d Q / d log(lambda))."""
    rng = np.random.default_rng(15)
    out, d = np.empty(5), np.empty((5, 3))
    p, m = np.empty(5), np.empty(5)
    checked = 0
    while checked < 60:
        eps, alpha = rng.uniform(0.05, 0.97), rng.uniform(-3.0, 3.0)
        gmax, _ = shape.g_extremes(eps, alpha)
        lam = 10 ** rng.uniform(-5, -0.2) * gmax
        if table_kernel.flagged(table.meta, table.data, math.acos(eps), abs(alpha), lam / gmax):
            continue
        table_kernel.integrals_grad(table.meta, table.data, eps, alpha, lam, out, d, True)
        for k, h in enumerate((1e-6, 1e-6, 1e-6 * lam)):
            x = [eps, alpha, lam]
            x[k] += h
            exact.integrals(*x, p)
            x[k] -= 2 * h
            exact.integrals(*x, m)
            fd = (p - m) / (2 * h)
            x_scale = (1 - eps, 1.0, lam)[k]
            force = math.hypot(out[0], out[1])
            scale = np.array([max(math.hypot(fd[0], fd[1]), force / x_scale)] * 2 + [max(abs(fd[2]), out[2] / x_scale)])
            assert np.all(np.abs(d[:3, k] - fd[:3]) <= 1e-3 * scale), (eps, alpha, lam, k, d[:, k], fd)
        checked += 1


def test_full_film_and_top_fallbacks(table):
    a, b = _table_and_exact(table, 0.5, 0.4, 1e9)  # lambda above the onset: closed form
    assert np.array_equal(a, b)
    a, b = _table_and_exact(table, 0.999, -1.0, 3.0)  # above eps_top: the exact solver
    assert np.array_equal(a, b)


def test_evaluate_with_table_matches_exact():
    kw = dict(
        clearance=15e-6,
        length=4e-3,
        radius=3e-3,
        viscosity=12e-3,
        dx=8e-6,
        dy=-3e-6,
        vx=2e-3,
        vy=1e-3,
        w_inner=3000.0,
        w_outer=900.0,
    )
    a = film.evaluate(**kw, method="table")
    b = film.evaluate(**kw, method="exact")
    assert math.isclose(a.fx, b.fx, rel_tol=1e-5) and math.isclose(a.fy, b.fy, rel_tol=1e-5)
    assert math.isclose(a.torque_outer, b.torque_outer, rel_tol=1e-5)
    assert math.isclose(a.peak_pressure, b.peak_pressure, rel_tol=1e-9)


def test_missing_and_corrupted_stores_are_refused(tmp_path, table):
    with pytest.raises(tables.TableError, match="not found.*frbfast build-tables"):
        tables.load(tmp_path / "nothing.zarr")
    bad = tmp_path / "bad.zarr"
    shutil.copytree(table.path, bad)
    chunk = next(p for p in (bad / "main_coef").rglob("*") if p.is_file() and p.name != "zarr.json")
    raw = bytearray(chunk.read_bytes())
    raw[len(raw) // 2] ^= 0xFF
    chunk.write_bytes(bytes(raw))
    with pytest.raises(tables.TableError, match="(checksum|unreadable).*frbfast build-tables"):
        tables.load(bad)


def test_mismatched_version_is_refused(tmp_path, table):
    import zarr

    old = tmp_path / "old.zarr"
    shutil.copytree(table.path, old)
    g = zarr.open_group(str(old), mode="r+")
    g.attrs["builder_version"] = "0"
    with pytest.raises(tables.TableError, match="builder 0.*frbfast build-tables"):
        tables.load(old)


def test_rebuild_is_bit_identical(tmp_path):
    grid = film_tables.Grid(n_theta=8, n_a=9, n_t=10)
    a = film_tables.build(tmp_path / "a", grid, workers=2, progress=False)
    b = film_tables.build(tmp_path / "b", grid, workers=1, progress=False)
    files_a = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    files_b = sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    assert files_a == files_b and files_a
    for f in files_a:
        assert (a / f).read_bytes() == (b / f).read_bytes(), f
    with pytest.raises(tables.TableError, match="accuracy check"):
        tables.load(a)  # so coarse a grid fails the accuracy check against the exact solver
    small = tables.load(a, accept_inaccurate=True)  # and passes its structural checks
    assert small.meta[table_kernel.M_NTH] == 8


def test_a_perturbed_table_with_its_checksum_recomputed_is_refused(tmp_path, table, capsys):
    """The checksum guards against corruption, the accuracy check against a wrong table."""
    import zarr

    from frbfast.cli import main

    bad = tmp_path / film_tables.DEFAULT_NAME
    shutil.copytree(table.path, bad)
    g = zarr.open_group(str(bad), mode="r+")
    g["main_coef"][...] = np.asarray(g["main_coef"][...]) * 1.01
    g.attrs["checksum_sha256"] = film_tables.checksum({k: np.asarray(g[k][...]) for k in film_tables.STORE_DTYPE})
    with pytest.raises(tables.TableError, match="accuracy check.*accept"):
        tables.load(bad)
    assert main(["build-tables", "--check", "--out", str(tmp_path), "--samples", "300"]) == 1
    assert "verdict: FAIL" in capsys.readouterr().out
    assert main(["build-tables", "--check", "--samples", "300"]) == 0  # the shipped one passes
    assert "verdict: PASS" in capsys.readouterr().out


def test_shipped_store_records_its_build(table):
    attrs = table.attrs
    assert attrs["kind"] == "frbfast film tables" and attrs["builder_version"] == film_tables.BUILDER_VERSION
    assert set(attrs["grid"]) == set(film_tables.Grid.__dataclass_fields__)
    assert "checksum_sha256" in attrs and "options" in attrs and "scaling" in attrs


def _bspline_weights(x, n):
    """Cell index and cubic B-spline weights and their derivatives at x (numpy, from the
    recurrence definition of the uniform cubic B-spline, not the kernel's closed forms)."""
    i = min(max(int(math.floor(x)), 0), n - 2)
    t = x - i
    w = np.array([(1 - t) ** 3, 3 * t**3 - 6 * t**2 + 4, -3 * t**3 + 3 * t**2 + 3 * t + 1, t**3]) / 6
    d = np.array([-3 * (1 - t) ** 2, 9 * t**2 - 12 * t, -9 * t**2 + 6 * t + 3, 3 * t**2]) / 6
    return i, w, d


def test_tricubic_contraction_matches_a_tensor_contraction(table):
    """The compiled (vectorised, stack-accumulated) tricubic against numpy's einsum over the
    4 x 4 x 4 x 5 coefficient block; the values-only path gives the same values bit for bit."""
    meta, data = table.meta, table.data
    nth, na, nw = int(meta[table_kernel.M_NTH]), int(meta[table_kernel.M_NA]), int(meta[table_kernel.M_NT])
    coef = data[int(meta[table_kernel.M_OFFMAIN]) : int(meta[table_kernel.M_OFFMAIN]) + (nth + 2) * (na + 2) * (nw + 2) * 5]
    coef = coef.reshape(nth + 2, na + 2, nw + 2, 5)
    rng = np.random.default_rng(21)
    for _ in range(300):
        x = (rng.uniform(0, nth - 1), rng.uniform(0, na - 1), rng.uniform(0, nw - 1))
        (i, wx, dx), (j, wy, dy), (k, wz, dz) = (_bspline_weights(x[a], n) for a, n in enumerate((nth, na, nw)))
        block = coef[i : i + 4, j : j + 4, k : k + 4]
        want = np.concatenate(
            [np.einsum("p,r,m,prmq->q", *w, block) for w in ((wx, wy, wz), (dx, wy, wz), (wx, dy, wz), (wx, wy, dz))]
        )
        bases = (table_kernel.spline_basis(x[0], nth), table_kernel.spline_basis(x[1], na), x[2])
        got = np.array(table_kernel._tricubic_grad(meta, data, *bases))
        scale = np.abs(block).reshape(-1, 5).max(axis=0)
        assert np.all(np.abs(got - want) <= 1e-13 * np.tile(scale, 4))
        assert np.array_equal(np.array(table_kernel._tricubic_values(meta, data, *bases)), got[:5])
