"""The benchmark runner's --quick mode: the sections that measure what runs cost (memory, a sweep, the cold
start), one test each (no timing assertions), and --quick's own output directory. The sections that measure
the models and their films: tests/test_benchmarks.py."""

import os
import subprocess
import sys

from benchmark_helpers import ROOT, run_quick


def test_quick_memory_section(tmp_path):
    res, md = run_quick(tmp_path, ["memory"])
    assert res["memory"]["memory"]["peak_rss_mb"] > 0
    assert res["memory"]["cli_memory"]["peak_rss_mb"] > res["memory"]["memory"]["peak_rss_mb"] * 0.5
    assert "## Memory" in md


def test_quick_sweep_section(tmp_path):
    res, md = run_quick(tmp_path, ["sweep"])
    assert res["sweep"]["n_runs"] == 3 and all(r["status"] == "complete" for r in res["sweep"]["rows"])
    assert "## Sweep" in md


def test_quick_coldstart_section(tmp_path):
    res, md = run_quick(tmp_path, ["coldstart"])
    cs = res["coldstart"]
    assert cs["quick_warm_cache"] is True and cs["point_mass_cold_median_s"] > 0 and cs["breakdown"]["compiles"] >= 0
    assert "## Cold start" in md


def test_quick_benchmarks_never_overwrite_the_full_results(tmp_path):
    """Without --out, --quick writes to a temporary directory, not benchmarks/RESULTS.md (shown with --report,
    which only writes RESULTS.md: the output directory is chosen before any section runs)."""
    md = ROOT / "benchmarks" / "RESULTS.md"
    before = md.read_bytes()
    env = dict(os.environ, TMPDIR=str(tmp_path))  # the temporary directory stays inside the test's own
    r = subprocess.run(
        [sys.executable, "-m", "benchmarks", "--quick", "--report"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        env=env,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    assert md.read_bytes() == before
    assert (tmp_path / "frbfast-benchmarks-quick" / "RESULTS.md").exists()
