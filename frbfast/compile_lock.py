"""One process at a time compiles a kernel into numba's cache; the others wait and load it.

numba writes a compiled function into its on-disk cache when it has compiled it, and two processes that
need the same function at the same time (two first runs started together, a run beside
``frbfast compile``, a machine's test workers) would otherwise both compile it, each for a minute on a
core of its own. :func:`compiling_alone` holds a file lock beside the function's cache entries
(``<cache>/frbfast-compile-<key>.lock``, an ``flock`` through the ``filelock`` library, freed by the
operating system when its process ends) while the block compiles or loads: the first process compiles,
the next waits for it and then finds the function in the cache. A function this process has compiled
or loaded already takes no lock; where no lock can be had (no cache directory, a read-only one, a wait
longer than :data:`WAIT_S`) the block runs without one, as numba would.
"""

from __future__ import annotations

import contextlib
import os
import re

WAIT_S = 900.0  # the longest wait for another process's compilation before compiling alongside it


@contextlib.contextmanager
def compiling_alone(dispatcher, key):
    """Run the block (which compiles or loads ``dispatcher``) while no other process holds the lock
    ``key`` (a name: a model and its film method, or the integrator) in ``dispatcher``'s cache directory."""
    lock = None if dispatcher.signatures else _acquire(dispatcher, key)
    try:
        yield
    finally:
        if lock is not None:
            lock.release()


def _acquire(dispatcher, key):
    """The held lock, or None where there is no cache directory to hold it in or the wait ran out."""
    from filelock import FileLock, Timeout

    path = lock_path(dispatcher, key)
    if path is None:
        return None
    try:
        os.makedirs(os.path.dirname(path), exist_ok=True)
        lock = FileLock(path, timeout=WAIT_S, thread_local=False)
        lock.acquire()
    except (OSError, Timeout):
        return None
    return lock


def lock_path(dispatcher, key):
    """The lock file of ``key`` beside ``dispatcher``'s numba cache entries, or None for a function
    compiled without ``cache=True``."""
    directory = getattr(getattr(dispatcher, "stats", None), "cache_path", None)
    if not directory:
        return None
    return os.path.join(directory, "frbfast-compile-" + re.sub(r"[^A-Za-z0-9_.-]", "_", str(key)) + ".lock")
