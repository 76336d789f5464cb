"""The benchmark runner's --quick mode runs and writes well-formed output (no timing assertions)."""

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def installed_package():
    """Where a Python started outside the repository imports frbfast from: the package the benchmarks measure."""
    r = subprocess.run(
        [sys.executable, "-c", "import frbfast; print(frbfast.__file__)"],
        cwd=tempfile.gettempdir(),
        env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"},
        capture_output=True,
        text=True,
    )
    return Path(r.stdout.strip()).resolve() if r.returncode == 0 else None


def test_quick_benchmarks_write_results(tmp_path):
    """The harness writes every section's results. It measures the installed frbfast (benchmarks/__init__.py),
    so it tests this tree only where this tree is what is installed (``pip install -e .``)."""
    installed = installed_package()
    if installed is None or ROOT not in installed.parents:
        pytest.skip(f"the benchmarks measure the installed frbfast ({installed}), not this tree ({ROOT})")
    r = subprocess.run(
        [sys.executable, "-m", "benchmarks", "--quick", "--out", str(tmp_path)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["quick"] is True and {"film", "runup", "memory", "sweep", "coldstart", "environment"} <= set(res)
    for row in res["film"]["film_eval"]:
        assert row["ns_median"] > 0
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
    assert res["memory"]["memory"]["peak_rss_mb"] > 0
    cs = res["coldstart"]
    assert cs["quick_warm_cache"] is True and cs["point_mass_cold_median_s"] > 0 and cs["breakdown"]["compiles"] >= 0
    assert res["memory"]["cli_memory"]["peak_rss_mb"] > res["memory"]["memory"]["peak_rss_mb"] * 0.5
    assert res["sweep"]["n_runs"] == 3 and all(r["status"] == "complete" for r in res["sweep"]["rows"])
    assert set(res["thermal"]["rows"]) == {"isothermal", "thermal", "thermal, temperatures coupled (n_slow 0)"}
    assert all(r["wall_s"] > 0 for r in res["thermal"]["rows"].values())
    assert [(p["frb"], p["sfrb"]) for p in res["sfrb"]["pairs"]] == [
        ("turbocharger", "turbocharger_sfrb"),
        ("point_mass", "semi_floating_point_mass"),
    ]
    assert all(p["ratio_sfrb_to_frb"] > 0 for p in res["sfrb"]["pairs"])
    md = (tmp_path / "RESULTS.md").read_text()
    for head in (
        "# Benchmark results",
        "## Film evaluation",
        "## Table accuracy",
        "## Run-up",
        "### Scaling",
        "## Memory",
        "## Sweep",
        "## Thermal run-up",
        "## Cold start",
        "## Semi-floating ring bearings",
    ):
        assert head in md


def test_quick_benchmarks_never_overwrite_the_full_results(tmp_path):
    """Without --out, --quick writes to a temporary directory, not benchmarks/RESULTS.md."""
    import os

    md = ROOT / "benchmarks" / "RESULTS.md"
    before = md.read_bytes()
    env = dict(os.environ, TMPDIR=str(tmp_path))  # the temporary directory stays inside the test's own
    r = subprocess.run(
        [sys.executable, "-m", "benchmarks", "--quick", "film"], cwd=ROOT, capture_output=True, text=True, timeout=600, env=env
    )
    assert r.returncode == 0, r.stderr[-2000:]
    assert md.read_bytes() == before
    assert (tmp_path / "frbfast-benchmarks-quick" / "RESULTS.md").exists()
