"""The run store is the record: a run reads back exactly, from the store alone, in any process and
in xarray; a store cut off mid-write reads only what was recorded; results pickle."""

import json
import pickle
import subprocess
import sys

import numpy as np
import pytest

import frbfast.runup as ru
from frbfast.cases import bundled_names, case_keys, from_toml, load_case, to_toml
from frbfast.store import RunStore, StoreError

OVERRIDES = {"C_inner": 2e-5, "mu_outer": 9e-3, "unbalance_kgm": 3e-8}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("store") / "run.zarr"
    case = load_case("point_mass", OVERRIDES)
    return ru.runup(case, out=out, t_end=0.12, progress=False)


@pytest.mark.parametrize("name", [n for n in bundled_names() if n != "sensitivity"])
def test_every_bundled_case_round_trips_through_its_toml(name):
    case = load_case(name)
    assert from_toml(case.name, to_toml(case_keys(case))) == case


def test_an_older_record_with_the_thesis_element_groups_still_reads():
    """Older stores recorded the demonstrator's element_groups (the source's table, which never set the mesh);
    a case key no more, it is dropped from such a record and refused in a case."""
    case = load_case("demonstrator")
    old = to_toml(case_keys(case)) + '\nelement_groups = [{ colour = "black", radius = 4e-3, length = 15.4e-3 }]\n'
    assert from_toml(case.name, old) == case
    with pytest.raises(ru.params.ParameterError, match="element_groups is not used"):
        load_case("demonstrator", {"element_groups": []})


def test_overrides_survive_a_fresh_process(run, tmp_path):
    """The store records every parameter: a fresh process rebuilds the overridden case from it."""
    npz = tmp_path / "back.npz"
    code = (
        "import numpy as np, frbfast.runup as ru; r = ru.load(%r); "
        "np.savez(%r, eps=r.eps_s_star, f=r.film('inner', 'force_n'), pk=r.film('outer', 'peak_pressure_pa'), "
        "c=r.case.frb.geometry.C_inner)"
    ) % (run.store, str(npz))
    subprocess.run([sys.executable, "-c", code], check=True)
    back = np.load(npz)
    assert float(back["c"]) == OVERRIDES["C_inner"]
    assert np.array_equal(back["eps"], run.eps_s_star)
    assert np.array_equal(back["f"], run.film("inner", "force_n"))
    assert np.array_equal(back["pk"], run.film("outer", "peak_pressure_pa"))


def test_load_refuses_a_case_that_did_not_make_the_run(run):
    with pytest.raises(StoreError, match="fingerprint"):
        ru.load(run.store, load_case("point_mass"))


def test_a_store_cut_off_mid_write_reads_only_the_recorded_rows(run, tmp_path):
    """kill -9 between a resize and the next record leaves zero-filled rows past the resume point."""
    import shutil

    import zarr

    copy = tmp_path / "cut.zarr"
    shutil.copytree(run.store, copy)
    n, k = RunStore.open(copy).recorded()
    g = zarr.open_group(str(copy), mode="r+", use_consolidated=False)
    for a, b in (("time", "y"), ("step_time", "y_step")):
        m = g[a].shape[0]
        g[a].resize((m + 500,))
        g[b].resize((m + 500, g[b].shape[1]))  # zeros past the recorded end, as after a kill
    back = ru.load(copy)
    assert len(back.t) == n == len(run.t) and len(back.t_step) == k == len(run.t_step)
    assert np.array_equal(back.y, run.y) and np.all(back.ring_speed_ratio[1:] > 0)
    import xarray as xr

    with xr.open_zarr(copy) as ds:  # consolidated metadata: the recorded shape
        assert ds.sizes["time"] == n


def test_xarray_opens_the_store_with_units_and_the_case(run):
    import xarray as xr

    with xr.open_zarr(run.store) as ds:
        assert ds.time.attrs["units"] == "s" and list(ds.state.values) == list(ru.STATE_NAMES)
        units = dict(zip(ds.state.values, ds.state_units.values))
        assert units["x_s"] == "m" and units["vy_r"] == "m/s" and units["w_r"] == "rad/s"
        rec = ds.attrs["frbfast_run"]
        assert rec["frbfast_version"] and rec["tables_checksum"] and rec["tables_accuracy"]["passes"]
        assert from_toml("x", rec["case_toml"]).frb.geometry.C_inner == OVERRIDES["C_inner"]
        assert rec["stats"]["accepted"] == run.stats["accepted"] > 0
        assert np.array_equal(ds.y.values, run.y) and ds.sizes["step"] == len(run.t_step)


def test_result_pickles_and_exports_to_xarray(run):
    back = pickle.loads(pickle.dumps(run))
    assert len(pickle.dumps(run)) < 20 * run.y.nbytes + 10**6  # the 69 MB table stays behind
    assert np.array_equal(back.film("inner", "peak_pressure_pa"), run.film("inner", "peak_pressure_pa"))
    ds = run.to_xarray()
    assert ds.x_s.attrs["units"] == "m" and ds.inner_force_n.attrs["units"] == "N"
    assert np.array_equal(ds.inner_force_n.values, run.film("inner", "force_n"))
    assert json.loads(ds.attrs["frbfast_run"])["case"] == "point_mass"


def test_film_outputs_are_at_the_accepted_steps(run):
    """Film outputs come from the step points the integrator accepted, the maxima too."""
    from frbfast.analysis.summary import film_maxima

    assert np.all(np.diff(run.t_step) > 0) and run.t_step[-1] == pytest.approx(0.12)
    assert len(run.film("inner", "force_n")) == len(run.t_step) == run.stats["accepted"]
    m = film_maxima(run)
    assert m["peak_pressure_inner_pa"]["value"] == run.film("inner", "peak_pressure_pa").max()


def test_an_older_or_foreign_store_is_refused_by_name(tmp_path):
    import zarr

    g = zarr.open_group(str(tmp_path / "x.zarr"), mode="w", zarr_format=3)
    g.attrs["frbfast_run"] = {"case": "point_mass"}
    with pytest.raises(StoreError, match="older frbfast"):
        ru.load(tmp_path / "x.zarr")
    with pytest.raises(StoreError, match="no result store"):
        ru.load(tmp_path / "nothing.zarr")
