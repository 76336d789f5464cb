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


def _held_while(mode, cache):
    """(time the child entered, its cache hits, time the lock was released) with the lock held for
    HOLD_S after the child started."""
    path = subprocess.run(  # the lock file as a process with this cache directory sees it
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
    with FileLock(path, thread_local=False):
        child = _start(mode, cache)
        time.sleep(HOLD_S)
        released = time.time()
    out, _ = child.communicate(timeout=300)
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
    with tempfile.TemporaryDirectory() as cache:
        entered, _, released = _held_while("compiled", cache)
        assert entered < released


def test_a_function_without_a_cache_has_no_lock():
    @njit(cache=False)
    def twice(x):
        return 2.0 * x

    assert compile_lock.lock_path(twice, "k") is None
    with compile_lock.compiling_alone(twice, "k"):
        assert twice(1.0) == 2.0
