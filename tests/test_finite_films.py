"""Finite-length films (docs/frb-model.md section 9) and the films' full torques (section 4).

Truth used here: the short film's pressure field integrated by scipy (frbfast.film.quadrature, which
integrates h dp/dtheta from the field's own derivative, not from the force), the finite-film solver
(frbfast.builders.reynolds, itself tested in test_reynolds.py against closed forms, limits and
Raimondi & Boyd's tables), and the finite table's own node values (a B-spline interpolates them).
"""

import math
import shutil

import numpy as np
import pytest

from frbfast import film, params
from frbfast.builders import finite_check
from frbfast.builders import finite_tables as builder
from frbfast.builders import reynolds
from frbfast.cases import load_case
from frbfast.film import dispatch, exact, finite_format, finite_kernel, finite_tables, packing, quadrature, splines, table_kernel
from frbfast.film.tables import TableError

TINY = "n_ld=4,n_theta=5,n_a=6,n_v=4,n_psi=64,n_zeta=8,ld_min=0.4,ld_max=0.9"
GEOM = dict(clearance=15e-6, length=4e-3, radius=3.0075e-3, viscosity=0.01)  # the thesis's inner film
STATES = [  # dx, dy, vx, vy, w_inner, w_outer: loaded, squeezing, whirling, nearly centred
    (7e-6, 3e-6, 0.01, 0.0, 2000.0, 500.0),
    (-9e-6, 6e-6, -0.02, 0.03, 15000.0, 4000.0),
    (2e-6, -1.2e-5, 0.0, 0.0, 8000.0, 3000.0),
    (1e-7, 2e-7, 0.001, -0.002, 1000.0, 0.0),
]


# ------------------------------------------------------------------------------ torques
def _pack(torque="full", dpc=101325.0):
    opts = params.FilmOptions(wedge="mean", torque=torque, cavitation_margin=dpc)
    return packing.pack_film(GEOM["clearance"], GEOM["length"], GEOM["radius"], GEOM["viscosity"], opts, "exact")


@pytest.mark.parametrize("dpc", [101325.0, 0.0], ids=["margin", "literal"])
@pytest.mark.parametrize("state", STATES[:3])
def test_pressure_gradient_torque_against_the_field(state, dpc):
    """The closed form -(e/2)(r/R)^2 F_t per surface against scipy's integral of -(r^2/2R) h dp/dtheta
    over the field, and the two surfaces' sum against the load couple -e F_t (to (C/R)^2)."""
    fp_full, fp_couette = _pack("full", dpc), _pack("couette", dpc)
    out = np.empty(dispatch.N_OUT)
    dispatch.calls_for(dispatch.method_of(fp_full)).outputs(
        fp_full, dispatch.NO_TABLE, dispatch.NO_TABLE, dispatch.FilmMotion(*state), out
    )
    cou = np.empty(dispatch.N_OUT)
    dispatch.calls_for(dispatch.method_of(fp_couette)).outputs(
        fp_couette, dispatch.NO_TABLE, dispatch.NO_TABLE, dispatch.FilmMotion(*state), cou
    )
    q = quadrature.film_outputs(fp_full, *state)
    qc = quadrature.film_outputs(fp_couette, *state)
    for k in (dispatch.O_TIN, dispatch.O_TOUT):
        p_closed, p_field = out[k] - cou[k], q[k] - qc[k]
        assert abs(p_closed - p_field) <= 1e-7 * abs(p_field) + 1e-12 * abs(cou[k]), (k, p_closed, p_field)
    couple = -(state[0] * q[dispatch.O_FY] - state[1] * q[dispatch.O_FX])  # -e F_t
    p_sum = (q[dispatch.O_TIN] - qc[dispatch.O_TIN]) + (q[dispatch.O_TOUT] - qc[dispatch.O_TOUT])
    assert abs(p_sum - couple) <= 2.0 * (GEOM["clearance"] / GEOM["radius"]) ** 2 * abs(couple) + 1e-15
    assert abs(couple) > 1e-3 * abs(cou[dispatch.O_TIN])  # the term matters at these states


def test_couette_option_is_the_thesis_torque():
    """torque = "couette": the two torques differ by (r_out / r_in)^2 only (the thesis's eqs. 2.13-2.14)."""
    out = np.empty(dispatch.N_OUT)
    dispatch.calls_for(dispatch.METHOD_EXACT).outputs(
        _pack("couette"), dispatch.NO_TABLE, dispatch.NO_TABLE, dispatch.FilmMotion(*STATES[0]), out
    )
    r_in = GEOM["radius"] - 0.5 * GEOM["clearance"]
    r_out = GEOM["radius"] + 0.5 * GEOM["clearance"]
    assert out[dispatch.O_TOUT] / out[dispatch.O_TIN] == pytest.approx(-((r_out / r_in) ** 2), rel=1e-14)


def test_thesis_cases_state_the_thesis_torque_and_the_default_is_physical():
    for name in ("verification", "point_mass"):
        assert load_case(name).options.torque == "couette"
    assert load_case("point_mass", {"torque": "full"}).options.torque == "full"
    assert params.FilmOptions().torque == "full"
    assert params.FilmOptions().film_model == "short"


@pytest.mark.parametrize("key,value,name", [("torque", "poiseuille", "torque"), ("film_model", "long", "film_model")])
def test_bad_formulation_names_are_refused(key, value, name):
    with pytest.raises(params.ParameterError, match=name):
        load_case("point_mass", {key: value})


def test_finite_films_need_the_table_method():
    with pytest.raises(params.ParameterError, match="film_model"):
        load_case("point_mass", {"film_model": "finite", "film": "exact"})
    with pytest.raises(params.ParameterError, match="film_model"):
        film.evaluate(**GEOM, dx=1e-6, dy=0.0, method="exact", film_model="finite")


# --------------------------------------------------------------------- a tiny table
@pytest.fixture(scope="module")
def dask_scheduler():
    """The address of one local Dask worker for this file's builds and checks: its process starts, and
    loads the solver's kernels, once."""
    from frbfast import cluster

    with cluster.client(n_workers=1) as client:
        yield client.scheduler.address


@pytest.fixture(scope="module")
def tiny(tmp_path_factory, dask_scheduler):
    """A tiny finite table built here on Dask (one local worker, a coarse solver grid: seconds)."""
    out = tmp_path_factory.mktemp("tiny")
    path = builder.build(out, finite_format.FiniteGrid.parse(TINY), scheduler=dask_scheduler, progress=False)
    return path


def test_tiny_table_reproduces_its_nodes(tiny):
    """At every node the kernel returns the builder's finite value (ratio x short film, to rounding),
    for alpha and -alpha (the parity), cavitated and at the onset."""
    import zarr

    t = finite_tables.load(tiny)
    z = zarr.open_group(str(tiny), mode="r")
    main, aux = z["main_nodes"][...], z["aux_nodes"][...]
    ld, th, a, v = t.grid.axes()
    worst = 0.0
    for il in (0, 2):
        sec = t.section(ld[il])
        for i in range(th.size):
            for j in range(a.size):
                for k in range(v.size - 1):  # cavitated nodes (v = 1 is the full film: next test)
                    eps, lam_f = math.cos(th[i]), math.exp(aux[il, i, j, 0])
                    lam = v[k] ** 2 * lam_f
                    for sg in (1.0, -1.0):
                        al = sg * a[j]
                        I = np.empty(5)
                        _, gmin = exact.integrals(eps, al, lam, I)
                        s = I.copy()
                        _, gmin_f = finite_kernel.integrals(
                            sec, 0, eps, al, math.cos(al), math.sin(al), lam, I, np.zeros((5, 3)), False, gmin
                        )
                        R = main[il, i, j, k]
                        G = complex(R[0], sg * R[1]) * complex(s[0], s[1])
                        K = complex(R[3], sg * R[4]) * complex(s[3], s[4])
                        worst = max(
                            worst,
                            abs(complex(I[0], I[1]) - G) / abs(G),
                            abs(I[2] - R[2] * s[2]) / s[2],
                            abs(complex(I[3], I[4]) - K) / abs(K),
                            abs(gmin_f - R[5] * gmin) / abs(gmin),
                        )
    # Rounding only: the node's state goes back through the kernel's coordinate maps (acos, log, asinh) and
    # the spline's coefficients, whose last bits differ between CPUs and code generators (1.0e-11 on one,
    # 1.3e-11 with numba's generic x86-64 code); the condition of acos near theta = 0 amplifies them. A node
    # read from the wrong cell or the wrong map is off by 1e-4 or more.
    assert worst < 1e-9, worst


def test_tiny_table_full_film_branch_and_continuity_at_the_onset(tiny):
    """Above the finite onset the film is full: the forces are R_G_full x the short full film's, J
    and K the full-film closed forms. The v = 1 nodes hold the full film's own solution, so across
    the onset the values are continuous: to rounding on the (theta, a) nodes, to the interpolation
    error between them (measured for the shipped table in test_shipped_table_continuous_at_the_onset)."""
    t = finite_tables.load(tiny)
    ld, th, a, _ = t.grid.axes()
    sec = t.section(ld[1])
    for eps, al in ((math.cos(th[1]), a[2]), (math.cos(th[3]), -a[4]), (math.cos(th[4]), a[1])):
        below, above = _across_onset(sec, eps, al)
        full = np.empty(5)
        exact.full_film(eps, al, full)
        assert above[2] == full[2] and above[3] == full[3] and above[4] == full[4]
        assert abs(complex(*above[:2]) - complex(*below[:2])) < 1e-7 * abs(complex(*above[:2]))
        assert abs(complex(*above[3:]) - complex(*below[3:])) < 1e-7 * above[2]  # K ~ eps J
        assert abs(above[2] - below[2]) < 1e-7 * above[2]


def _across_onset(sec, eps, al):
    lam_f = finite_check.onset(sec, eps, al)
    below, above = np.empty(5), np.empty(5)
    for lam, I in ((lam_f * (1 - 1e-9), below), (lam_f * (1 + 1e-9), above)):
        _, gmin = exact.integrals(eps, al, lam, I)
        finite_kernel.integrals(sec, 0, eps, al, math.cos(al), math.sin(al), lam, I, np.zeros((5, 3)), False, gmin)
    return below, above


def test_tiny_table_derivatives_against_differences(tiny):
    """The kernel's d/d(eps, alpha, lambda) (chain rule through theta, |alpha|, v and lambda*_f and
    the s^-p scalings) against central differences; the last four states at v < 0.22, where the v
    nodes are closest (lambda / lambda*_f from 1e-4 to 0.05)."""
    sec = finite_tables.load(tiny).section(0.7)
    rng = np.random.default_rng(3)

    def f(e, a_, lam):
        I = np.empty(5)
        _, gmin = exact.integrals(e, a_, lam, I)
        finite_kernel.integrals(sec, 0, e, a_, math.cos(a_), math.sin(a_), lam, I, np.zeros((5, 3)), False, gmin)
        return I

    for n in range(12):
        eps, al = rng.uniform(0.1, 0.95), rng.uniform(-3.0, 3.0)
        lam = (rng.uniform(0.05, 0.9) if n < 8 else 10 ** rng.uniform(-4.0, -1.3)) * finite_check.onset(sec, eps, al)
        I, dI = np.empty(5), np.empty((5, 3))
        exact.integrals(eps, al, lam, I)
        exact.integrals_grad_fd(eps, al, lam, dI)
        finite_kernel.integrals(sec, 0, eps, al, math.cos(al), math.sin(al), lam, I, dI, True, np.nan)
        num = np.empty((5, 3))
        for d, h in enumerate((1e-6, 1e-6, 1e-6 * lam)):
            xp, xm = [eps, al, lam], [eps, al, lam]
            xp[d] += h
            xm[d] -= h
            num[:, d] = (f(*xp) - f(*xm)) / (2 * h)
        scale = np.abs(num).max(axis=1, keepdims=True)
        assert np.max(np.abs(num - dI) / scale) < 1e-5


def test_tiny_table_continuous_across_cell_borders(tiny):
    """Values and first derivatives continuous across the (theta, a, v) cell borders (C2 splines)."""
    t = finite_tables.load(tiny)
    sec = t.section(0.55)
    _, th, a, v = t.grid.axes()

    def val(eps, al, u):
        lam = u * u * finite_check.onset(sec, eps, al)
        I, dI = np.empty(5), np.empty((5, 3))
        _, gmin = exact.integrals(eps, al, lam, I)
        exact.integrals_grad_fd(eps, al, lam, dI)
        finite_kernel.integrals(sec, 0, eps, al, math.cos(al), math.sin(al), lam, I, dI, True, gmin)
        return I, dI

    d = 1e-9
    for eps, al, u in ((math.cos(th[2]), 1.1, 0.4), (0.6, a[3], 0.55), (0.5, 2.2, v[2])):
        if eps == math.cos(th[2]):
            pts = [(math.cos(th[2] - d), al, u), (math.cos(th[2] + d), al, u)]
        elif al == a[3]:
            pts = [(eps, al - d, u), (eps, al + d, u)]
        else:
            pts = [(eps, al, u - d), (eps, al, u + d)]
        (I1, D1), (I2, D2) = val(*pts[0]), val(*pts[1])
        assert np.all(np.abs(I1 - I2) <= 1e-6 * np.abs(I1) + 1e-12)
        assert np.all(np.abs(D1 - D2) <= 1e-4 * np.abs(D1).max(axis=1, keepdims=True) + 1e-10)


def test_section_at_a_length_node_is_the_stored_spline(tiny):
    """At an L/D node the section is the stored 4-D spline contracted there (to rounding): the L/D
    interpolant passes through its nodes, the inverse force included."""
    t = finite_tables.load(tiny)
    g = t.grid
    ld = t.grid.axes()[0]
    for il in range(g.n_ld):
        x = table_kernel.spline_basis(float(il), g.n_ld)
        i, w = x[0], x[1:5]
        main = sum(w[p] * t.main_coef[i + p] for p in range(4))
        aux = sum(w[p] * t.aux_coef[i + p] for p in range(4))
        sec = t.section(ld[il])
        stored = np.concatenate([aux.ravel(), main.ravel()])
        assert np.allclose(sec[finite_kernel.N_HEADER :], stored, rtol=1e-12, atol=1e-12 * np.abs(stored).max())


def test_length_interpolant_is_exact_for_the_inverse_force_law():
    """Node values F(L/D) = F0 / (1 + c (L/D)^2) (the short film's force with a finite-length
    correction of that form) come back exactly between the nodes, as 1 / F is quadratic in L/D; the
    other quantities are interpolated as they are (a cubic comes back exactly)."""
    ld = np.linspace(0.4, 1.2, 5)
    F0, c = 3.0 - 1.5j, 0.8 + 0.3j
    cubic = lambda x: 0.2 - x + 0.7 * x**3
    values = np.zeros((5, 2, 3))
    for i, x in enumerate(ld):
        F = F0 / (1.0 + c * x * x)
        values[i, :, 0], values[i, :, 1], values[i, :, 2] = F.real, F.imag, cubic(x)
    for x in (0.43, 0.7, 0.95, 1.17):
        w = splines.node_weights((x - 0.4) / 0.8 * 4, 5)
        v = finite_tables._values_at(w, values, (0, 1))
        assert complex(v[0, 0], v[0, 1]) == pytest.approx(F0 / (1.0 + c * x * x), rel=1e-13)
        assert v[1, 2] == pytest.approx(cubic(x), rel=1e-13)


def test_build_resumes_to_the_same_bytes(tiny, tmp_path, dask_scheduler):
    """An interrupted build (some rows in its work store) resumes to a table identical to a whole one."""
    grid = finite_format.FiniteGrid.parse(TINY)
    work = builder._open_work(tmp_path / (finite_format.DEFAULT_NAME + builder.WORK_SUFFIX), grid)
    for i, k in ((0, 0), (2, 3), (3, 1)):
        builder._store_row(work, i, k, builder.row(grid, i, k))
    path = builder.build(tmp_path, grid, scheduler=dask_scheduler, progress=False)
    a, b = finite_tables.load(path), finite_tables.load(tiny)
    assert a.attrs["checksum_sha256"] == b.attrs["checksum_sha256"]
    assert not (tmp_path / (finite_format.DEFAULT_NAME + builder.WORK_SUFFIX)).exists()


def test_a_refined_grid_reuses_the_rows_a_table_holds_at_its_nodes(tiny, tmp_path):
    """Halving the tiny table's L/D spacing over its range: every second L/D row is the table's own,
    copied as stored, and what a solve at that node gives bit for bit; the new rows are left to solve.
    Another solver grid, or another builder version, shares no row."""
    import zarr

    from frbfast.cli import main as frbfast_command

    coarse = finite_format.FiniteGrid.parse(TINY)
    fine = finite_format.FiniteGrid.parse(TINY.replace("n_ld=4", "n_ld=7"))
    attrs = dict(zarr.open_group(str(tiny), mode="r").attrs)
    pairs = builder.shared_rows(fine, attrs)
    assert pairs == {(2 * i, k): (i, k) for i in range(coarse.n_ld) for k in range(coarse.n_theta)}
    assert "480 of them copied from the reused table, the other 360 solved" in finite_format.build_estimate(fine, 1, len(pairs))
    work = builder._open_work(tmp_path / "w.zarr", fine)
    assert builder.reuse(work, fine, tiny) == coarse.n_ld * coarse.n_theta
    assert builder.reuse(work, fine, tiny) == 0  # done already
    done = work["done"][...]
    assert done[::2].all() and not done[1::2].any()
    src = zarr.open_group(str(tiny), mode="r")
    assert np.array_equal(work["main_nodes"][4], src["main_nodes"][2], equal_nan=False)
    main, aux, rich = builder.row(fine, 4, 3)  # the copied row, solved at its node again
    assert np.array_equal(main, work["main_nodes"][4, 3]) and np.array_equal(aux, work["aux_nodes"][4, 3])
    assert np.array_equal(rich, work["richardson_force"][4, 3])
    assert builder.shared_rows(finite_format.FiniteGrid.parse(TINY.replace("n_psi=64", "n_psi=96")), attrs) == {}
    assert builder.shared_rows(fine, dict(attrs, builder_version="4")) == {}
    # a build that reuses every row solves none and writes the table's own bytes
    path = builder.build(tmp_path / "again", coarse, n_workers=1, progress=False, reuse_from=tiny)
    assert finite_tables.load(path).attrs["checksum_sha256"] == finite_tables.load(tiny).attrs["checksum_sha256"]
    # the command refuses a store that is no table by name, before building anything
    command = ["build-tables", "--film-model", "finite", "--reuse", str(tmp_path), "--out", str(tmp_path / "x")]
    assert frbfast_command(command) == 2
    assert not (tmp_path / "x").exists()


def test_repack_from_nodes_gives_the_built_bytes(tiny, tmp_path):
    """A table re-packed from a built table's node values (no finite solves) is the built table,
    byte for byte: the way the shipped table moved to builder version 2 from its version-1 nodes."""
    import zarr

    old = tmp_path / "old.zarr"
    shutil.copytree(tiny, old)
    zarr.open_group(str(old), mode="r+").attrs["builder_version"] = "1"
    with pytest.raises(TableError, match="version 1, whose nodes re-pack in seconds"):
        finite_tables.load(old)
    path = builder.repack(old, tmp_path / "new")
    a, b = finite_tables.load(path), finite_tables.load(tiny)
    assert a.attrs["checksum_sha256"] == b.attrs["checksum_sha256"]
    assert np.array_equal(a.main_coef, b.main_coef) and np.array_equal(a.aux_coef, b.aux_coef)


@pytest.mark.parametrize(
    "fields",
    [
        "v_map=asinh,v_end0=0.001,v_end1=0.015",
        "v_map=asinh,v_end0=0.01,v_end1=0.003",
        "v_map=asinh,v_end0=0.5,v_end1=1.0",
        "v_map=quadratic,v_slope0=0.05",
        "v_map=quadratic,v_slope0=0.1",
        "v_map=quadratic,v_slope0=1.0",
    ],
)
def test_v_node_maps(fields):
    """The run-time kernel's v coordinate (compiled) maps the builder's v nodes back to the uniform
    y = k / (n_v - 1) within rounding, its dy/dv matches central differences of its y, y is increasing;
    the quadratic map with slope 1 is the identity, bit for bit (version 2's uniform nodes)."""
    g = finite_format.FiniteGrid.parse(f"n_v=21,{fields}")
    p = g.v_map_parameters()
    nodes = g.axes()[3]
    assert nodes[0] == 0.0 and nodes[-1] == 1.0 and np.all(np.diff(nodes) > 0)
    y = np.array([finite_kernel.v_coordinate(float(v), *p)[0] for v in nodes[:-1]])
    assert np.allclose(y, np.linspace(0.0, 1.0, 21)[:-1], rtol=0, atol=2e-15)  # dy/dv up to ~1 / c: a few ulps
    v = np.linspace(1e-3, 1 - 1e-3, 199)
    yv = np.array([finite_kernel.v_coordinate(float(x), *p) for x in v])
    assert np.all(np.diff(yv[:, 0]) > 0)
    h = 1e-6
    fd = np.array([(finite_kernel.v_coordinate(x + h, *p)[0] - finite_kernel.v_coordinate(x - h, *p)[0]) / (2 * h) for x in v])
    assert np.allclose(yv[:, 1], fd, rtol=1e-7, atol=0)
    if fields.endswith("v_slope0=1.0"):
        assert all(finite_kernel.v_coordinate(float(x), *p)[0] == x for x in v)


@pytest.mark.parametrize("version", ["2", "3"])
def test_older_tables_read_with_their_own_v_nodes(tiny, tmp_path, version):
    """A version-2 store (no v map in its grid: uniform v nodes) and a version-3 store (the quadratic
    map with its v_slope0) are read with their own nodes: the kernel returns node k's stored value at
    the v the store's grid gives node k (the tiny table's value there: its ratio times the short film
    at the state it was built at)."""
    import zarr

    assert finite_tables.load(tiny).grid.v_map == "asinh"
    old = tmp_path / f"v{version}.zarr"
    shutil.copytree(tiny, old)
    attrs = zarr.open_group(str(old), mode="r+").attrs
    grid = {k: v for k, v in attrs["grid"].items() if k not in ("v_map", "v_end0", "v_end1", "v_slope0")}
    if version == "3":
        grid["v_slope0"] = 0.1
    attrs.update({"builder_version": version, "grid": grid})
    del attrs["v_nodes"]  # versions 2 and 3 did not record their nodes
    del attrs["grid_sha256"]  # nor their grid's checksum
    t = finite_tables.load(old)
    assert t.grid.v_map == "quadratic" and t.grid.v_slope0 == (0.1 if version == "3" else 1.0)
    z = zarr.open_group(str(old), mode="r")
    main, aux = z["main_nodes"][...], z["aux_nodes"][...]
    ld, th, a, read_at = t.grid.axes()
    built_at = finite_tables.load(tiny).grid.axes()[3]
    assert not np.allclose(read_at, built_at)
    sec = t.section(ld[1])
    eps, al = math.cos(th[2]), a[3]
    lam_f = math.exp(aux[1, 2, 3, 0])
    for k in range(t.grid.n_v - 1):
        s = np.empty(5)
        exact.integrals(eps, al, built_at[k] ** 2 * lam_f, s)
        I = np.empty(5)
        finite_kernel.integrals(
            sec, 0, eps, al, math.cos(al), math.sin(al), read_at[k] ** 2 * lam_f, I, np.zeros((5, 3)), False, np.nan
        )
        G = complex(*main[1, 2, 3, k, :2]) * complex(s[0], s[1])
        assert abs(complex(I[0], I[1]) - G) < 1e-11 * abs(G), k


def test_loader_refuses_a_table_whose_v_nodes_its_map_misplaces(tiny, tmp_path):
    """The builder records the v nodes; a loader whose v map puts them elsewhere (by one part in 1e12
    here; in the field: a changed map or its constants) would read the values at the wrong lambda, and refuses."""
    import zarr

    assert zarr.open_group(str(tiny), mode="r").attrs["v_nodes"] == [float(v) for v in finite_tables.load(tiny).grid.axes()[3]]
    moved = tmp_path / "moved.zarr"
    shutil.copytree(tiny, moved)
    attrs = zarr.open_group(str(moved), mode="r+").attrs
    nodes = list(attrs["v_nodes"])
    nodes[1] *= 1.0 + 1e-12
    attrs["v_nodes"] = nodes
    with pytest.raises(TableError, match="grid attributes do not match their checksum"):
        finite_tables.load(moved)  # an edit is caught by the grid's checksum first
    attrs["grid_sha256"] = finite_format.grid_checksum(dict(attrs))  # a builder whose map differs
    with pytest.raises(TableError, match="v nodes"):
        finite_tables.load(moved)


@pytest.mark.parametrize("field, value", [("ld_max", 1.5), ("n_psi", 128), ("v_map", "quadratic")])
def test_loader_refuses_a_table_whose_grid_attributes_were_edited(tiny, tmp_path, field, value):
    """The grid places every value (its L/D range, its maps): an edited grid attribute outside the content
    checksum would move the values to other states, and is refused by the grid's own checksum."""
    import zarr

    edited = tmp_path / "edited.zarr"
    shutil.copytree(tiny, edited)
    attrs = zarr.open_group(str(edited), mode="r+").attrs
    attrs["grid"] = dict(attrs["grid"], **{field: value})
    with pytest.raises(TableError, match="grid attributes do not match their checksum"):
        finite_tables.load(edited)


def test_loader_refuses_damaged_tables_and_uncovered_lengths(tiny, tmp_path, monkeypatch):
    import zarr

    bad = tmp_path / "bad.zarr"
    shutil.copytree(tiny, bad)
    g = zarr.open_group(str(bad), mode="r+")
    c = g["main_coef"][...]
    c[1, 1, 1, 1, 0] += 1e-3
    g["main_coef"][...] = c
    with pytest.raises(TableError, match="checksum"):
        finite_tables.load(bad)
    with pytest.raises(TableError, match="not found"):
        finite_tables.load(tmp_path / "none.zarr")
    monkeypatch.setenv("FRBFAST_CACHE", str(tmp_path / "empty"))
    with pytest.raises(TableError, match=r"L/D = 3\.5.*build-tables --film-model finite"):
        finite_tables.table_for(3.5, "inner film")


def test_percentile_intervals_hold_the_population_percentile_as_often_as_they_say():
    """The check's percentile intervals (order statistics bounded by the binomial): their coverage,
    P(r <= B <= s - 1) for B ~ binomial(n, q), is at least the confidence asked for; on samples of a known
    distribution (exponential: q-quantile -log(1 - q)) they hold it that often; an end the sample cannot
    bound is None."""
    from scipy.stats import binom

    for n, q in ((200, 0.5), (1000, 0.99), (10000, 0.99), (10000, 0.999)):
        r = int(binom.ppf(0.025, n, q))
        s = int(binom.ppf(0.975, n, q)) + 1
        assert binom.cdf(s - 1, n, q) - binom.cdf(r - 1, n, q) >= 0.95
    rng = np.random.default_rng(17)
    held = {"p50": 0, "p99": 0}
    trials = 400
    for _ in range(trials):
        p = finite_check.percentiles(rng.exponential(size=1000))
        for key, q in (("p50", 0.5), ("p99", 0.99)):
            lo, hi = p[key + "_interval"]
            held[key] += lo <= -math.log(1.0 - q) <= hi
        assert p["p99.9_interval"][1] is None and p["p99.9_interval"][0] <= p["p99.9"] <= p["max"]
    assert all(0.93 <= h / trials <= 0.995 for h in held.values()), held


# ------------------------------------------------------------------ the shipped table
# The shipped table's measured accuracy against the solver (benchmarks/RESULTS.md, "Finite-length films",
# builder version 5, 10,000 random states): forces median 6.3e-5, 99th percentile 1.2e-3, 99.9th 3.3e-3, worst
# 7.1e-3 (eps 0.990, lambda near 0, a separating film; 1.3e-2 in a second sample of 10,000); J 99.9th 6.3e-3,
# worst 2.5e-2; the peak 99.9th 3.1e-2, worst 4.3e-2. The force bound is above the 99.9th percentile, the J
# (torque) bound above J's 99.9th (version 4's band shear: 99.9th 1.6e-2, its bound 4e-2), the peak's kept at
# version 4's (the seeded sample's worst is far below it).
SHIPPED_FORCE_TOL = 5e-3
SHIPPED_J_TOL = 1e-2
SHIPPED_SHEAR_TOL = 4e-2


def test_shipped_table_against_the_solver_on_random_states(dask_scheduler):
    """A sample of random states (the full study: `frbfast build-tables --film-model finite --check`)."""
    rep = finite_check.check(finite_tables.shipped_path(), n=8, seed=11, scheduler=dask_scheduler)
    assert np.median(rep["force"]) < 1e-3, rep
    assert np.max(rep["force"]) < SHIPPED_FORCE_TOL, rep
    assert np.max(rep["J"]) < SHIPPED_J_TOL and np.max(rep["peak"]) < SHIPPED_SHEAR_TOL, rep
    # the drag's error relative to J is at most that relative to abs(K): abs(K) <= J, the full-film weight
    # times e^(i psi) / H integrated against the same weight times 1 / H
    assert np.all(rep["drag_of_J"] <= rep["drag"] * (1.0 + 1e-12)) and np.max(rep["drag_of_J"]) < SHIPPED_J_TOL, rep


# States where the version-3 table (v nodes at 0.1 y + 0.9 y^2, 15 of them) was worst, (L/D, eps, alpha (rad),
# v = sqrt(lambda / lambda*_f)): in its last cell before the onset it was off by 4.1e-3, 3.7e-3, 3.1e-3 and
# 2.1e-3 (version 4: 4e-5 and below); below its first node (v = 0.0117) by 0.17 (version 4: 1.2e-2).
NEAR_ONSET = [
    (1.14, 0.9319, 2.47, 0.9522),
    (0.70, 0.9651, -2.99, 0.9487),
    (0.60, 0.8791, -1.58, 0.9801),
    (1.09, 0.3059, 2.72, 0.9622),
]
NEAR_ZERO = [(0.72, 0.9881, 2.83, 0.0017)]


def test_shipped_table_near_both_ends_of_v(dask_scheduler):
    """The v nodes crowd toward both ends (builder version 4, docs/frb-model.md section 9), where the
    force is not smooth in v: near the onset within 2e-4, at v = 0.0017 in the steepest film the table
    covers (eps 0.988, a separating film) within 2e-2, where the nodes of version 3 gave 2e-3 .. 4e-3 and 0.17."""
    rows = [
        (ld, eps, al, v * v * finite_check.onset(finite_tables.table_for(ld).section(ld), eps, al))
        for ld, eps, al, v in NEAR_ONSET + NEAR_ZERO
    ]
    rep = finite_check.check_states(finite_tables.shipped_path(), np.array(rows), scheduler=dask_scheduler)
    n = len(NEAR_ONSET)
    assert np.max(rep["force"][:n]) < 2e-4, rep
    assert np.max(rep["force"][n:]) < 2e-2, rep


def test_shipped_table_continuous_at_the_onset():
    """Between the (theta, a) nodes the two sides of the onset differ by the table's interpolation error."""
    sec = finite_tables.table_for(0.65).section(0.65)
    rng = np.random.default_rng(5)
    for _ in range(20):
        eps, al = math.cos(rng.uniform(math.acos(0.99), 0.5 * math.pi)), rng.uniform(-math.pi, math.pi)
        below, above = _across_onset(sec, eps, al)
        assert abs(complex(*above[:2]) - complex(*below[:2])) < SHIPPED_FORCE_TOL * abs(complex(*above[:2]))
        assert abs(above[2] - below[2]) < SHIPPED_J_TOL * above[2]


def test_evaluate_finite_against_the_solver():
    """frbfast.film.evaluate(film_model="finite") (the run-time kernel on the shipped table) against
    the reference solver on physical states of the thesis's inner film."""
    fp = _pack("full")
    for st in STATES[:3]:
        r = film.evaluate(
            **GEOM, dx=st[0], dy=st[1], vx=st[2], vy=st[3], w_inner=st[4], w_outer=st[5], method="table", film_model="finite"
        )
        ref = reynolds.film_outputs(fp, *[np.array([x]) for x in st], grid=reynolds.Grid(256, 32))[0]
        f_ref = math.hypot(ref[dispatch.O_FX], ref[dispatch.O_FY])
        assert math.hypot(r.fx - ref[dispatch.O_FX], r.fy - ref[dispatch.O_FY]) < SHIPPED_FORCE_TOL * f_ref
        assert abs(r.torque_inner - ref[dispatch.O_TIN]) < SHIPPED_J_TOL * abs(ref[dispatch.O_TIN])
        short = film.evaluate(**GEOM, dx=st[0], dy=st[1], vx=st[2], vy=st[3], w_inner=st[4], w_outer=st[5], method="table")
        assert short.force > 1.1 * r.force  # the short film is the stiffer one at L/D 0.67


@pytest.mark.slow
def test_runup_window_films_against_the_solver(tmp_path):
    """A run-up window with finite films (point_mass at constant 60,000 RPM, 20 ms): the film outputs the
    run recorded at its accepted steps against the reference solver called at the same states. (The
    integrator cannot call the solver itself, a sparse LU in Python; comparing along the run's own
    trajectory checks the table where the run goes.)"""
    import frbfast.runup as ru
    from dataclasses import replace

    case = load_case("point_mass", {"film_model": "finite", "torque": "full", "shaft_speed_rpm": 60000.0, "t_end": 0.02})
    r = ru.runup(case, out=tmp_path / "w", progress=False)
    assert r.status == "complete"
    g = case.frb.geometry
    fi, fo = packing.frb_films(g, replace(case.options, film_model="short"), method="exact")
    names = ("x_s", "y_s", "x_r", "y_r", "vx_s", "vy_s", "vx_r", "vy_r", "w_r")
    Y = {k: r.state(k, at="steps") for k in names}
    ws = r.step_shaft_speed_rpm * 2 * math.pi / 60
    idx = np.linspace(len(ws) // 2, len(ws) - 1, 4).astype(int)
    inner = reynolds.film_outputs(
        fi,
        Y["x_s"][idx] - Y["x_r"][idx],
        Y["y_s"][idx] - Y["y_r"][idx],
        Y["vx_s"][idx] - Y["vx_r"][idx],
        Y["vy_s"][idx] - Y["vy_r"][idx],
        ws[idx],
        Y["w_r"][idx],
        grid=reynolds.Grid(256, 32),
    )
    outer = reynolds.film_outputs(
        fo,
        Y["x_r"][idx],
        Y["y_r"][idx],
        Y["vx_r"][idx],
        Y["vy_r"][idx],
        Y["w_r"][idx],
        np.zeros(idx.size),
        grid=reynolds.Grid(256, 32),
    )
    for which, ref in (("inner", inner), ("outer", outer)):
        f_ref = np.hypot(ref[:, dispatch.O_FX], ref[:, dispatch.O_FY])
        assert np.allclose(r.film(which, "force_n")[idx], f_ref, rtol=SHIPPED_FORCE_TOL), which
        t_ref = ref[:, dispatch.O_TOUT if which == "inner" else dispatch.O_TIN]
        assert np.allclose(r.film(which, "torque_on_ring_nm")[idx], t_ref, rtol=SHIPPED_J_TOL), which
        # the film's state the run recorded (what the pressure-profile plot solves the field at) is the
        # state's own kinematics, as the short exact film's outputs give them
        for q, col in (("eps", dispatch.O_EPS), ("squeeze_wedge_speed_1_s", dispatch.O_V), ("lam", dispatch.O_LAM)):
            assert np.allclose(r.film(which, q)[idx], ref[:, col], rtol=1e-12, atol=0.0), (which, q)
        assert np.allclose(r.film(which, "alpha_rad")[idx], ref[:, dispatch.O_ALPHA], rtol=0.0, atol=1e-12), which
    # the pressure-profile figure solves each film's field at the step nearest its speed: its highest
    # mid-plane pressure is the film's peak pressure the run recorded there (a finite film peaks at mid-plane;
    # 7e-7 and 5e-8 apart here: the table's peak against the solver's, the profile sampled every degree)
    from frbfast import plots

    fig = plots.pressure_profiles(r, [60000.0])
    i = min(int(np.searchsorted(r.step_shaft_speed_rpm, 60000.0)), len(ws) - 1)
    for line, which in zip(fig.axes[0].get_lines(), ("inner", "outer")):
        assert np.isclose(line.get_ydata().max() * 1e6, r.film(which, "peak_pressure_pa")[i], rtol=1e-3), which


@pytest.mark.slow
def test_rotor_runs_with_finite_films(tmp_path):
    """A finite-element rotor (the demonstrator, reduced) runs with finite films: each film reads its own
    section (the record names each film's L/D and table), and its films are softer than short ones."""
    import frbfast.runup as ru
    from frbfast.models import beam_case

    runs = {}
    for model in ("short", "finite"):
        case = beam_case.from_spec(load_case("demonstrator", {"film_model": model}), n_modes=4)
        runs[model] = ru.runup(case, t_end=0.05, out=tmp_path / model, progress=False)
        assert runs[model].status == "complete"
    rec = runs["finite"].meta["finite_tables"]
    assert [f["film"] for f in rec] == ["inner", "outer"] and rec[0]["length_ratio"] != rec[1]["length_ratio"]
    assert runs["short"].meta["finite_tables"] is None
    ecc = {m: np.max(r.film("inner", "eps")) for m, r in runs.items()}
    assert ecc["finite"] > ecc["short"]


def test_a_second_build_of_the_same_work_store_is_refused_and_a_stale_lock_taken_over(tmp_path, monkeypatch):
    """A work store another live build holds is refused, naming the process and the lock; the lock of
    a process that is gone is taken over, and the lock is removed when the build ends."""
    import os
    import subprocess
    import sys

    grid = finite_format.FiniteGrid.parse(TINY)
    work_path = tmp_path / (finite_format.DEFAULT_NAME + builder.WORK_SUFFIX)
    lock = tmp_path / (finite_format.DEFAULT_NAME + builder.WORK_SUFFIX + ".lock")
    live = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        lock.write_text(str(live.pid))
        with pytest.raises(builder.WorkStoreBusy, match=f"process {live.pid}") as e:
            builder.compute(grid, work_path, n_workers=1, progress=False)
        assert str(lock) in str(e.value)
    finally:
        live.kill()
        live.wait()
    lock.write_text(str(live.pid))  # its process is gone now: a stale lock
    work = builder._open_work(work_path, grid)
    done = work["done"][...]
    done[...] = True  # nothing left to compute: no Dask needed here
    work["done"][...] = done
    held = []
    real = builder._compute
    monkeypatch.setattr(builder, "_compute", lambda *a: held.append(lock.read_text()) or real(*a))
    builder.compute(grid, work_path, n_workers=1, progress=False)
    assert held == [str(os.getpid())]  # held by this build while it ran
    assert not lock.exists()
