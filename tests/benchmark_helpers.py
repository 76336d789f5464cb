"""What the tests of the benchmark runner share: running ``python -m benchmarks --quick`` on this tree."""

import functools
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@functools.cache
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


def run_quick(tmp_path, sections):
    """``python -m benchmarks --quick --out tmp_path SECTIONS``: its results.json and RESULTS.md. It measures
    the installed frbfast (benchmarks/__init__.py), so it tests this tree only where this tree is what is
    installed (``pip install -e .``): skipped elsewhere."""
    installed = installed_package()
    if installed is None or ROOT not in installed.parents:
        pytest.skip(f"the benchmarks measure the installed frbfast ({installed}), not this tree ({ROOT})")
    r = subprocess.run(
        [sys.executable, "-m", "benchmarks", "--quick", "--out", str(tmp_path), *sections],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["quick"] is True and set(res) == {*sections, "environment", "quick"}
    md = (tmp_path / "RESULTS.md").read_text()
    assert md.startswith("# Benchmark results")
    return res, md
