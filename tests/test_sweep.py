"""Sweeps: specs, a real two-worker LocalCluster against the same runs one by one, failures,
restarts, Latin hypercube samples and the response surface."""

import math

import numpy as np
import pytest

from frbfast import sweep as sw
from frbfast.params import ParameterError

SPEC = {
    "sweep": {"name": "small", "base": "point_mass", "t_end": 0.5, "dt": 2e-5, "whirl_hz": [150.0]},
    "variants": [{"name": "larger L_inner", "L_inner": 5e-3}, {"name": "step floor too high", "h_min": 1e-3}],
}
VOLATILE = ("wall_time_s", "error")  # wall time, and the error's store path (differs by out dir)


def _same(a, b):
    for k in a:
        if k in VOLATILE:
            continue
        va, vb = a[k], b[k]
        if isinstance(va, float) and math.isnan(va):
            assert isinstance(vb, float) and math.isnan(vb), k
        else:
            assert va == vb, (k, va, vb)


def test_sweep_on_a_local_cluster_matches_runs_one_by_one(tmp_path):
    spec = sw.build_spec(SPEC)
    assert [r.name for r in spec.runs] == ["reference", "larger L_inner", "step floor too high"]
    res = sw.sweep(spec, tmp_path / "s", n_workers=2, progress=False)
    assert res.executed == 3
    by_one = [sw.run_one(r, tmp_path / "one", spec.whirl_hz, spec.parameters, spec.base_values) for r in spec.runs]
    for a, b in zip(res.rows, by_one):
        _same(a, b)
    ok, longer, failed = res.rows
    assert ok["status"] == "complete" and longer["status"] == "complete" and ok["L_inner"] == 4e-3
    assert longer["L_inner"] == 5e-3 and ok["frsr_min"] != longer["frsr_min"]
    assert failed["status"] == "failed" and "step size underflow" in failed["error"]
    assert failed["error"].split(";")[0] == by_one[2]["error"].split(";")[0]
    table = sw.read_table(tmp_path / "s")
    assert list(table["name"]) == [r["name"] for r in res.rows] and np.isnan(table["frsr_min"][2])
    assert (tmp_path / "s" / "sweep.csv").read_text().count("\n") == 4
    import matplotlib.image as mpimg
    from frbfast import report

    img = mpimg.imread(report.write_tornado(res, tmp_path / "s" / "tornado.png"))
    assert img.shape[1] >= 1000 and img[..., :3].std() > 0.02
    again = sw.sweep(spec, tmp_path / "s", n_workers=2, progress=False)  # restart: nothing left to run
    assert again.executed == 0
    for a, b in zip(again.rows, res.rows):
        _same(a, b)


def test_bad_specs_are_refused_before_anything_runs():
    with pytest.raises(ParameterError, match="unknown key 'C_iner'"):
        sw.build_spec({"sweep": {"base": "point_mass"}, "variants": [{"C_iner": 1e-5}]})
    with pytest.raises(ParameterError, match="needs base"):
        sw.build_spec({"variants": [{"L_inner": 1e-3}]})
    with pytest.raises(ParameterError, match="no runs"):
        sw.build_spec({"sweep": {"base": "point_mass"}})
    with pytest.raises(ParameterError, match=r"sample C_inner = \[2e-05, 1e-05\]"):
        sw.build_spec({"sweep": {"base": "point_mass"}, "sample": {"n": 4, "C_inner": [2e-5, 1e-5]}})


def test_grid_and_latin_hypercube_runs():
    spec = sw.build_spec(
        {
            "sweep": {"base": "point_mass"},
            "grid": {"L_inner": [3e-3, 4e-3], "C_inner": [1e-5, 2e-5]},
            "sample": {"method": "lhs", "n": 10, "seed": 3, "mu_inner": [0.01, 0.02]},
        }
    )
    assert len(spec.runs) == 4 + 10 and spec.kind == "grid+lhs"
    mu = np.array([dict(r.overrides)["mu_inner"] for r in spec.runs[4:]])
    strata = np.floor((mu - 0.01) / 0.001).astype(int)  # one sample in each tenth of the range
    assert sorted(strata) == list(range(10))
    assert len({r.run_id for r in spec.runs}) == len(spec.runs)


def test_bundled_sensitivity_study_has_nine_runs():
    spec = sw.load_spec("sensitivity")
    assert len(spec.runs) == 9 and spec.runs[0].name == "reference"
    assert set(spec.parameters) == {"L_inner", "L_outer", "C_inner", "C_outer", "mu_inner", "mu_outer"}


def test_response_surface_recovers_a_known_function():
    rng = np.random.default_rng(0)
    x = rng.uniform([10e-6, 0.01], [20e-6, 0.03], (40, 2))
    y = 150000.0 + 4e9 * (x[:, 0] - 15e-6) - 2e6 * (x[:, 1] - 0.02)  # a smooth "jump speed"
    rows = [{"status": "complete", "C_inner": a, "mu_inner": b, "jump_speed_rpm": v} for (a, b), v in zip(x, y)]
    for kind in ("gp", "poly"):
        rs = sw.response_surface(rows, ["C_inner", "mu_inner"], "jump_speed_rpm", kind=kind)
        assert rs.cv_rmse < 0.01 * np.std(y) and rs.cv_r2 > 0.999 and rs.predictive
        # jump above 150,000 RPM at mid viscosity (0.02): C_inner > 15 um
        ((lo, hi),) = rs.where("C_inner", above=150000.0, fixed={"mu_inner": 0.02})
        assert abs(lo - 15e-6) < 0.1e-6 and hi == pytest.approx(x[:, 0].max())
    with pytest.raises(ParameterError, match="need at least"):
        sw.response_surface(rows[:2], ["C_inner"], "jump_speed_rpm")


def test_primary_jump_is_where_whirl_1_vanishes():
    onset = {"rpm": 6500.0, "events": ["shaft in ring whirl appears (WR 0.45)"]}
    change = {"rpm": 122500.0, "events": ["dominant whirl changes from ring in housing to shaft in ring"]}
    vanish = {"rpm": 138500.0, "events": ["ring in housing whirl vanishes (WR 0.15)"]}
    assert sw.primary_jump([onset, change, vanish]) == 138500.0
    assert sw.primary_jump([onset, change]) == 122500.0
    assert math.isnan(sw.primary_jump([onset])) and math.isnan(sw.primary_jump([]))


def test_a_response_surface_on_pure_noise_says_it_predicts_nothing():
    rng = np.random.default_rng(3)
    x = rng.uniform([10e-6, 0.01], [20e-6, 0.03], (30, 2))
    rows = [
        {"status": "complete", "C_inner": a, "mu_inner": b, "jump_speed_rpm": v}
        for (a, b), v in zip(x, rng.normal(150000.0, 5000.0, 30))
    ]
    for kind in ("gp", "poly"):
        rs = sw.response_surface(rows, ["C_inner", "mu_inner"], "jump_speed_rpm", kind=kind)
        assert not rs.predictive and (rs.cv_r2 <= 0 or rs.p_value > sw.SIGNIFICANCE)
        assert "predicts nothing" in rs.verdict() and rs.as_dict()["predictive"] is False


def test_tornado_labels_each_bar_with_its_own_variant():
    """Each panel has its own order; the label of every bar is the variant whose change it shows."""
    from types import SimpleNamespace

    ref = {"name": "reference", "status": "complete", "jump_speed_rpm": 100.0, "frsr_min": 0.2}
    rows = [
        ref,
        {"name": "a", "status": "complete", "jump_speed_rpm": 90.0, "frsr_min": 0.3},
        {"name": "b", "status": "complete", "jump_speed_rpm": 150.0, "frsr_min": 0.21},
        {"name": "c", "status": "complete", "jump_speed_rpm": None, "frsr_min": 0.1},
        {"name": "d", "status": "failed", "jump_speed_rpm": 120.0, "frsr_min": 0.2},
    ]
    res = SimpleNamespace(rows=rows, spec=SimpleNamespace(whirl_hz=(1000.0,)))
    assert sw.tornado_bars(res, "jump_speed_rpm") == [("b", 50.0), ("a", -10.0), ("c", None), ("d", None)]
    bars = sw.tornado_bars(res, "frsr_min")
    assert [b[0] for b in bars] == ["c", "a", "b", "d"] and bars[0][1] == pytest.approx(-50.0)
    from frbfast import plots_studies

    fig = plots_studies.tornado(sw.tornado_panels(res, ["jump_speed_rpm", "frsr_min"]))
    for ax, out in zip(fig.axes, ["jump_speed_rpm", "frsr_min"]):
        labels = [t.get_text() for t in ax.get_yticklabels()]
        want = sw.tornado_bars(res, out)
        assert [lab.split(" ")[0] for lab in labels] == [n for n, _ in want][::-1] or [lab.split(" ")[0] for lab in labels] == [
            n for n, _ in want
        ]
        for lab, (name, ch) in zip(sorted(labels), sorted(want)):
            assert lab.startswith(name) and (("no value" in lab) if ch is None else f"{ch:+.1f} %" in lab)


def test_a_relative_base_is_resolved_on_the_client(tmp_path, monkeypatch):
    """A spec's base case file is named relative to the spec (or the current directory) and sent to the
    workers as an absolute path: a worker elsewhere reads the same file, not its own of that name."""
    from frbfast.sweep import load_spec

    d = tmp_path / "study"
    d.mkdir()
    (d / "mine.toml").write_text('base = "point_mass"\nC_inner = 2.5e-5\n')
    (d / "s.toml").write_text('[sweep]\nbase = "mine.toml"\n[grid]\nm_ring = [0.003]\n')
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "mine.toml").write_text('base = "point_mass"\nC_inner = 9e-6\n')
    monkeypatch.chdir(elsewhere)
    spec = load_spec(d / "s.toml")
    assert spec.base == str((d / "mine.toml").resolve())
    assert spec.runs[0].case().frb.geometry.C_inner == 2.5e-5


def test_a_sweep_whose_stores_would_not_fit_is_refused_before_it_runs(tmp_path, monkeypatch):
    """The stores' size is each run's (t_end / dt + 2) rows of its 9 states and the time, 8 bytes each
    (the point mass: 0.5 s at 2e-5 s, three runs); with less free disk than that the sweep stops at once."""
    import shutil
    from collections import namedtuple

    from frbfast.sweep import execute

    spec = sw.build_spec(SPEC)
    assert execute.storage_bytes(spec.runs) == pytest.approx(3 * (0.5 / 2e-5 + 2) * 10 * 8)
    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda path: usage(10**6, 10**6 - 1000, 1000))
    with pytest.raises(ParameterError, match="stores need about"):
        execute.sweep(spec, tmp_path / "s", progress=False)
    assert not (tmp_path / "s" / "runs").exists()


def test_two_local_clusters_at_once_say_nothing_of_their_ports():
    """Two embedded clusters at once (two sweeps, or a sweep beside a table build): each scheduler serves its
    HTTP routes on a free port of its own (frbfast serves no dashboard), so neither wants 8787 and neither
    warns that it is in use."""
    import warnings

    from frbfast import cluster

    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        with cluster.client(n_workers=0) as a, cluster.client(n_workers=0) as b:
            assert a.scheduler.address != b.scheduler.address
    assert not [w for w in seen if "is already in use" in str(w.message)], [str(w.message) for w in seen]
