"""One writer per result store: an operating-system file lock beside the store, and who holds it.

A run that writes a store holds ``<store>.lock`` (an ``flock`` through the ``filelock`` library, so
the operating system releases it when the writing process ends in any way, kill -9 included) and
describes itself in ``<store>.writer.json``: host, process id and start time (UTC). A second run
into the same store is refused with that description; a description left behind by a writer that
is gone (its lock free) is taken over with a message. A store whose record says "running" while no
process holds its lock was left by a writer that died: :func:`writer_alive` tells a reader so.

The lock is as reliable as ``flock`` on the file system that holds the store: on a local disk
always; on a network file system only where that system forwards locks.
"""

from __future__ import annotations

import json
import os
import socket
import time
from pathlib import Path

LOCK_WAIT_S = 1.0  # a writer waits this long for a lock that a reader holds for a moment


class LockError(RuntimeError):
    """The store is being written by another process, or its lock file cannot be made (the message
    says which, and who holds it)."""


def utc_now():
    """The time now, UTC, as ISO 8601 to the second ("2026-12-18T16:20:57Z")."""
    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())


def lock_path(store_path):
    """The lock file of the store at ``store_path``: beside it, in the run's directory."""
    p = Path(store_path)
    return p.with_name(p.name + ".lock")


def holder_path(store_path):
    """The file that describes the store's writer (host, pid, start time) while it writes."""
    p = Path(store_path)
    return p.with_name(p.name + ".writer.json")


def _describe(info):
    return f"process {info.get('pid', '?')} on host {info.get('host', '?')}, writing since {info.get('started_utc', '?')}"


def _read_holder(store_path):
    try:
        return json.loads(holder_path(store_path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}


class WriterLock:
    """The lock a run holds while it writes the store at ``store_path`` (a context manager).

    ``acquire`` raises :class:`LockError` naming the holder if another process
    writes the store; ``took_over`` is then the description of a dead writer whose lock it took
    (or None)."""

    def __init__(self, store_path):
        self.store_path = Path(store_path)
        self.took_over = None
        self._lock = None

    def acquire(self):
        from filelock import FileLock, Timeout

        self.store_path.parent.mkdir(parents=True, exist_ok=True)
        lock = FileLock(str(lock_path(self.store_path)), timeout=LOCK_WAIT_S, thread_local=False)
        try:
            lock.acquire()
        except Timeout:
            raise LockError(
                f"{str(self.store_path)!r} is being written by {_describe(_read_holder(self.store_path))}"
                f" (lock {str(lock_path(self.store_path))!r}): wait for that run to end, or give "
                "another output directory"
            ) from None
        except OSError as exc:
            raise LockError(
                f"{str(self.store_path)!r}: cannot create its lock file "
                f"{str(lock_path(self.store_path))!r} ({exc.strerror or exc})"
            ) from None
        self._lock = lock
        left = _read_holder(self.store_path)
        if left:
            self.took_over = _describe(left)
        info = dict(host=socket.gethostname(), pid=os.getpid(), started_utc=utc_now())
        holder_path(self.store_path).write_text(json.dumps(info), encoding="utf-8")
        return self

    def release(self):
        if self._lock is None:
            return
        try:
            holder_path(self.store_path).unlink(missing_ok=True)
        finally:
            self._lock.release()
            self._lock = None

    def __enter__(self):
        return self.acquire()

    def __exit__(self, *exc):
        self.release()


def writer_alive(store_path):
    """True while a process holds the store's writer lock (a run writes it now), else False."""
    from filelock import FileLock, Timeout

    lp = lock_path(store_path)
    if not lp.exists():
        return False
    lock = FileLock(str(lp), timeout=0, thread_local=False)
    try:
        lock.acquire()
    except Timeout:
        return True
    except OSError:  # a read-only run directory: nobody can be writing there
        return False
    lock.release()
    return False
