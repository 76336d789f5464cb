"""The benchmark runner's --quick mode runs each section that measures the models and their films and writes
well-formed output (no timing assertions); the sections that measure what runs cost (memory, a sweep, the
cold start) are in tests/test_benchmarks_costs.py. One test per section, each in its test worker's process
(the kernels the suite compiled are loaded there already), spread test by test over the two workers at the
suite's end (tests/conftest.py)."""

import pytest
from benchmark_helpers import run_quick


def test_quick_film_section(tmp_path):
    res, md = run_quick(tmp_path, ["film"])
    assert res["film"]["film_eval"] and all(row["ns_median"] > 0 for row in res["film"]["film_eval"])
    assert "## Film evaluation" in md and "## Table accuracy" in md


def test_quick_runup_section(tmp_path):
    res, md = run_quick(tmp_path, ["runup"])
    assert res["runup"]["five_ways"]
    for window in res["runup"]["five_ways"].values():
        assert [r["method"] for r in window["rows"]] == [
            "frbfast (tables)",
            "frbfast (tables, simplified Newton)",
            "frbfast (exact film)",
            "scipy LSODA",
            "scipy BDF",
            "scipy Radau",
        ]
        assert all(r["wall_median_s"] > 0 and r["rsr_err"] >= 0 for r in window["rows"])
    assert "## Run-up" in md and "### Scaling" in md


def test_quick_finite_section(tmp_path):
    res, md = run_quick(tmp_path, ["finite"])
    fin = res["finite"]
    assert {"accuracy", "visited", "cost", "results", "sensitivity", "shear_convergence"} <= set(fin)
    assert fin["accuracy"]["samples"] > 0 and all(fin["accuracy"][k]["max"] >= 0 for k in ("force", "J", "drag", "drag_of_J"))
    assert "## Finite-length films" in md and "| drag, of J |" in md


def test_quick_turbocharger_section(tmp_path):
    res, md = run_quick(tmp_path, ["turbocharger"])
    assert res["turbocharger"]["cost_ratio_reduced_to_point_mass"] > 0
    assert "## The turbocharger run-up" in md


def test_quick_semi_floating_section(tmp_path):
    res, md = run_quick(tmp_path, ["sfrb"])
    assert [(p["frb"], p["sfrb"]) for p in res["sfrb"]["pairs"]] == [
        ("turbocharger", "turbocharger_sfrb"),
        ("point_mass", "semi_floating_point_mass"),
    ]
    assert all(p["ratio_sfrb_to_frb"] > 0 for p in res["sfrb"]["pairs"])
    assert "## Semi-floating ring bearings" in md


def test_quick_thermal_section(tmp_path):
    res, md = run_quick(tmp_path, ["thermal"])
    assert set(res["thermal"]["rows"]) == {"isothermal", "thermal", "thermal, temperatures coupled (n_slow 0)"}
    assert all(r["wall_s"] > 0 for r in res["thermal"]["rows"].values())
    assert "## Thermal run-up" in md


def test_quick_shear_section(tmp_path):
    res, md = run_quick(tmp_path, ["shear"])
    rows = res["shear"]["rows"]
    assert len(rows) == 2 and all(len(r["J"]) == 3 and r["grid_vs_extrapolation"] >= 0 for r in rows)
    assert "## Finite films' shear against finer grids" in md
    assert "| the 32 x 4 grid against 128 x 16 |" in md and "builder" not in md  # the quick grids are not the builder's


def test_shear_errors_recover_a_first_order_sequence():
    """Integrals converging at exactly first order (J* + c h, h halved twice): the extrapolation is J* itself,
    the order 1, and the errors what c h gives."""
    from benchmarks.shear_bench import _errors

    star = (5.0, -1.0, 0.5)
    c = (0.4, 0.1, -0.2)
    vals = [[s + ci * h for s, ci in zip(star, c)] for h in (1.0, 0.5, 0.25)]
    e = _errors(list(star), vals)
    assert e["order_J"] == pytest.approx(1.0)
    assert e["grid_vs_extrapolation"] == pytest.approx(0.4 / 5.0) and e["J_grid_vs_extrapolation"] == pytest.approx(0.08)
    assert e["grid_vs_finest"] == pytest.approx(0.75 * 0.4 / 5.0) and e["table_vs_extrapolation"] == pytest.approx(0.0, abs=1e-15)
