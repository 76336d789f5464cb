"""Every temporary file or directory a test makes (a run-up without ``out``, a refused command's output
directory, a child process's) lands in the test's own temporary directory, which pytest removes: the
suite leaves nothing in the system's temporary directory.

The suite's time is mostly numba compiling each model once into its cache. While the tests compile the
point mass, ``frbfast compile`` (started once, by the first test worker) compiles the models that
later tests need (the cache is shared and written atomically: a kernel both compile is simply written twice); the
benchmark harness test, which runs every model in child processes, goes last, when the cache is warm.
"""

import os
import subprocess
import sys
import tempfile
import warnings

import pytest
import threadpoolctl

AHEAD = ("rotor", "thermal", "thermal_rotor")
# Both cores are busy already (the tests and the background compile): a first run's integrator compiles in
# its own process, not in a third one (tests/test_first_contact.py runs the child on its own).
os.environ["FRBFAST_COMPILE_ASIDE"] = "0"
# Two test workers on two cores: linear algebra on one thread each (numpy's BLAS would start a thread per core
# in each worker, and the two would spin against each other), in the workers and in the processes they start.
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
threadpoolctl.threadpool_limits(1)


def pytest_collection_modifyitems(session, config, items):
    items.sort(key=lambda item: item.nodeid.startswith("tests/test_benchmarks.py"))  # stable: order kept


@pytest.fixture(scope="session", autouse=True)
def _compile_ahead():
    if os.environ.get("PYTEST_XDIST_WORKER", "gw0") != "gw0":  # one background compile, not one per worker
        yield
        return
    err = tempfile.TemporaryFile(mode="w+")
    proc = subprocess.Popen(
        [sys.executable, "-m", "frbfast.cli", "compile", *AHEAD, "--quiet"], stdout=subprocess.DEVNULL, stderr=err
    )
    yield
    if proc.poll() is None:  # a short session ends before it: what it compiled so far stays cached
        proc.kill()
    if proc.wait() > 0:  # it failed: say why (the tests then compiled the models themselves)
        err.seek(0)
        warnings.warn(f"the background `frbfast compile {' '.join(AHEAD)}` failed: {err.read()[-2000:]}", stacklevel=1)
    err.close()


@pytest.fixture(autouse=True)
def _temporary_files_stay_in_the_test(tmp_path, monkeypatch):
    own = tmp_path / "tmp"
    own.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(own))
    monkeypatch.setenv("TMPDIR", str(own))
    yield
