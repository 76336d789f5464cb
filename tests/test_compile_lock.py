"""One process at a time compiles a kernel into numba's cache: another that needs it waits for the
lock and then loads it; a process that has the kernel already, or a function without a cache, takes
no lock."""

import os
import subprocess
import sys
import tempfile
import time

from filelock import FileLock
from numba import njit

from frbfast import compile_lock

# a child process: enters compiling_alone for frbfast.film.shape.H (compiled first where asked) and
# prints the time it entered and whether H was then loaded from the cache rather than compiled
_CHILD = r"""
import sys, time
from frbfast import compile_lock
from frbfast.film import shape
if sys.argv[1] == "compiled":
    shape.H(0.3, 0.5, 1.0, 0.2)
with compile_lock.compiling_alone(shape.H, "lock-test"):
    entered = time.time()
    shape.H(0.3, 0.5, 1.0, 0.2)
print(entered, sum(shape.H.stats.cache_hits.values()))
"""

HOLD_S = 3.0


def _start(mode, cache):
    return subprocess.Popen(
        [sys.executable, "-c", _CHILD, mode],
        stdout=subprocess.PIPE,
        text=True,
        cwd=tempfile.gettempdir(),
        env=dict(os.environ, NUMBA_CACHE_DIR=cache),
    )


CHILD_S = 300.0  # far longer than a child takes to import and compile; one waiting for the lock never ends


def _lock_path(cache):
    """The lock file of the test's key as a process with this cache directory sees it (created empty)."""
    path = subprocess.run(
        [
            sys.executable,
            "-c",
            "from frbfast import compile_lock; from frbfast.film import shape; "
            "print(compile_lock.lock_path(shape.H, 'lock-test'))",
        ],
        capture_output=True,
        text=True,
        check=True,
        cwd=tempfile.gettempdir(),
        env=dict(os.environ, NUMBA_CACHE_DIR=cache),
    ).stdout.strip()
    assert path.startswith(cache)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    return path


def _held_while(mode, cache):
    """(time the child entered, its cache hits, time the lock was released) with the lock held for
    HOLD_S after the child started."""
    with FileLock(_lock_path(cache), thread_local=False):
        child = _start(mode, cache)
        time.sleep(HOLD_S)
        released = time.time()
    out, _ = child.communicate(timeout=CHILD_S)
    assert child.returncode == 0
    entered, hits = out.split()
    return float(entered), int(hits), released


def test_a_process_needing_a_kernel_another_compiles_waits_and_then_loads_it():
    with tempfile.TemporaryDirectory() as cache:
        subprocess.run(
            [sys.executable, "-c", _CHILD, "compiled"],
            check=True,
            capture_output=True,
            env=dict(os.environ, NUMBA_CACHE_DIR=cache),
        )
        entered, hits, released = _held_while("fresh", cache)
        assert entered >= released and hits == 1  # it waited for the lock, then found the kernel in the cache


def test_a_process_that_has_the_kernel_takes_no_lock():
    """The child compiles the kernel itself first, then enters compiling_alone: it finishes while this
    process holds the lock (however long its import and compile take), which a child waiting for the lock
    could not."""
    with tempfile.TemporaryDirectory() as cache:
        with FileLock(_lock_path(cache), thread_local=False):
            child = _start("compiled", cache)
            try:
                child.communicate(timeout=CHILD_S)
            except subprocess.TimeoutExpired:
                child.kill()
                child.communicate()
                raise AssertionError(f"the child did not finish in {CHILD_S:.0f} s while the lock was held") from None
        assert child.returncode == 0


def test_a_function_without_a_cache_has_no_lock():
    @njit(cache=False)
    def twice(x):
        return 2.0 * x

    assert compile_lock.lock_path(twice, "k") is None
    with compile_lock.compiling_alone(twice, "k"):
        assert twice(1.0) == 2.0
