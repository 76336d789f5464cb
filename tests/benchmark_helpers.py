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
    """``python -m benchmarks --quick --out tmp_path SECTIONS`` in this process (its kernels are this
    worker's, loaded once): its results.json and RESULTS.md, and the command they record. The runner
    measures the installed frbfast (benchmarks/__init__.py), so it tests this tree only where this tree
    is what is installed (``pip install -e .``): skipped elsewhere."""
    installed = installed_package()
    if installed is None or ROOT not in installed.parents:
        pytest.skip(f"the benchmarks measure the installed frbfast ({installed}), not this tree ({ROOT})")
    if str(ROOT) not in sys.path:  # importable however pytest was started (benchmarks/ sits beside tests/)
        sys.path.append(str(ROOT))
    from benchmarks.__main__ import main

    argv = ["--quick", "--out", str(tmp_path), *sections]
    assert main(argv) == 0
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["quick"] is True and set(res) == {*sections, "environment", "quick"}
    assert res["environment"]["command"] == "python -m benchmarks " + " ".join(argv)
    md = (tmp_path / "RESULTS.md").read_text()
    assert md.startswith("# Benchmark results")
    return res, md
