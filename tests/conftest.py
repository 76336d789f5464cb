"""Every temporary file or directory a test makes (a run-up without ``out``, a refused command's output
directory, a child process's) lands in the test's own temporary directory, which pytest removes: the
suite leaves nothing in the system's temporary directory.

The suite's time is mostly numba compiling each model once into its cache, which the two test workers share
(each test file runs on one worker, its tests grouped by file: pytest-xdist's loadgroup). The files that take
longest start first; the benchmark harness's go last, when the cache is warm, test by test, so that the two
workers end together.
"""

import os
import tempfile

import pytest
import threadpoolctl

# Both cores are busy already (two test workers): a first run's integrator compiles in its own process, not in
# a third one (tests/test_first_contact.py runs the child on its own).
os.environ["FRBFAST_COMPILE_ASIDE"] = "0"
# Two test workers on two cores: linear algebra on one thread each (numpy's BLAS would start a thread per core
# in each worker, and the two would spin against each other), in the workers and in the processes they start.
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
threadpoolctl.threadpool_limits(1)

# the files that take longest from an empty cache, longest first (measured on 2 cores); the others follow in
# their own order, then the benchmark harness's
FIRST = (
    "test_bad_inputs.py",  # its first run-up compiles the point mass and the integrator
    "test_finite_films.py",
    "test_thermal_runup.py",
    "test_full_runup.py",
    "test_model_contract.py",
    "test_full_runup_models.py",
    "test_sealed_damper.py",
    "test_first_contact.py",
    "test_integrator.py",
    "test_thermal.py",
    "test_turbocharger.py",
)
LAST = ("test_benchmarks.py", "test_benchmarks_costs.py")


def _rank(item):
    name = item.path.name
    return (name in LAST, FIRST.index(name) if name in FIRST else len(FIRST))


def pytest_collection_modifyitems(session, config, items):
    items.sort(key=_rank)  # stable: the order within a file, and among the others, is kept
    for item in items:
        if item.path.name not in LAST:  # a file's tests on one worker: they share its kernels and fixtures
            item.add_marker(pytest.mark.xdist_group(item.path.name))


@pytest.fixture(autouse=True)
def _temporary_files_stay_in_the_test(tmp_path, monkeypatch):
    own = tmp_path / "tmp"
    own.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(own))
    monkeypatch.setenv("TMPDIR", str(own))
    yield
