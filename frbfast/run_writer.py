"""How a run-up writes its store safely: one writer per store (its lock), a kill -TERM taken as Ctrl-C,
and the chunks stored in order from a background thread while the integrator fills the next."""

from __future__ import annotations

import contextlib
import math
import warnings

import numpy as np

from .results import load, make_result
from .store import StoreError, StoreWarning
from .store_lock import LockError, WriterLock


@contextlib.contextmanager
def one_writer(out):
    """Hold the store's writer lock (:mod:`frbfast.store_lock`) while the run writes it; a lock left
    by a writer that is gone is taken over with a warning (:class:`frbfast.store.StoreWarning`)."""
    try:
        lock = WriterLock(out).acquire()
    except LockError as exc:
        raise StoreError(str(exc)) from None
    try:
        if lock.took_over:
            warnings.warn(
                f"{str(out)!r}: took over the store from a writer that is gone ({lock.took_over})", StoreWarning, stacklevel=5
            )
        yield
    finally:
        lock.release()


@contextlib.contextmanager
def sigterm_as_interrupt():
    """SIGTERM (``kill``, a batch system's stop) raises KeyboardInterrupt as Ctrl-C does, so that the
    store says "interrupted" and where; only in the main thread (a Dask worker's run keeps its own)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def _raise(signum, frame):
        raise KeyboardInterrupt(f"signal {signum}")

    try:
        previous = signal.signal(signal.SIGTERM, _raise)
    except (ValueError, OSError):  # no signals here (an embedded interpreter)
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


class ChunkWriter:
    """Stores output chunks in a background thread, in order: each chunk's outputs, then the
    store's resume point after it. ``wait_for(i)`` blocks until the chunk last submitted from
    buffer i is stored (and re-raises its error); ``close()`` waits for everything."""

    def __init__(self, store, guard=None):
        from concurrent.futures import ThreadPoolExecutor

        self._store = store
        self._guard = guard
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="frbfast-store")
        self._pending = {}
        self._failed = False

    def _write(self, t, y, ts, ys, fields):
        if self._failed:  # never store a chunk after one that was not stored
            return
        try:
            self._store.append(t, y)
            self._store.append_steps(ts, ys)
            self._store.update(**fields)
            if self._guard is not None:  # the validity checks overlap the next chunk's integration
                self._guard.check(ts, ys)
        except BaseException:
            self._failed = True
            raise

    def submit(self, i, t, y, ts, ys, fields):
        self._pending[i] = self._pool.submit(self._write, t, y, ts, ys, fields)

    def wait_for(self, i):
        f = self._pending.pop(i, None)
        if f is not None:
            f.result()

    def close(self, raise_errors=True):
        try:
            for i in list(self._pending):
                try:
                    self.wait_for(i)
                except BaseException:
                    if raise_errors:
                        raise
        finally:
            self._pending.clear()
            self._pool.shutdown(wait=True)


class OutputBuffers:
    """Where the integrator writes its outputs, which a writer thread then stores (radau_chunk releases
    the GIL, so the store's I/O overlaps the integration). A run whose outputs fit ``keep_bytes``
    writes them straight into the result's arrays (consecutive views, nothing read back at the end); a
    longer one cycles two chunk buffers (constant memory) and the result is read from the store. Step
    points go to two buffers of their own, of chunk rows (steps are fewer than outputs; a chunk also
    ends when one is full)."""

    def __init__(self, store, chunk, t_end, dt, n_state, start, resume, keep_bytes):
        self.n_cap = int(math.floor(t_end / dt * (1.0 + 1e-9))) + 2
        self.keep = self.n_cap * (n_state + 1) * 8 <= keep_bytes
        self.n_state = n_state
        if self.keep:
            self.all_t, self.all_y = np.empty(self.n_cap), np.empty((self.n_cap, n_state))
            self.step_parts = []
            if start.k_out > 0:
                self.all_t[: start.k_out], self.all_y[: start.k_out] = store.read(0, start.k_out)
            if start.k_step > 0:
                self.step_parts.append(store.read_steps())
        else:
            self.bufs = [(np.empty(chunk), np.empty((chunk, n_state))) for _ in range(2)]
        if resume and not self.keep:
            store.verify()  # every recorded chunk intact before the run goes on (kept rows: read, so checked)
        self.step_bufs = [(np.empty(chunk), np.empty((chunk, n_state))) for _ in range(2)]
        self.chunk = chunk

    def outputs(self, i_buf, k_out):
        """The (t, y) buffers the next chunk's outputs go into."""
        if self.keep:
            m = min(self.chunk, self.n_cap - k_out)
            return self.all_t[k_out : k_out + m], self.all_y[k_out : k_out + m]
        return self.bufs[i_buf]

    def kept_steps(self, ts, ys):
        if self.keep:
            self.step_parts.append((ts.copy(), ys.copy()))

    def result(self, store, case, k_out, p, tab):
        """The run's :class:`RunupResult`: from the kept arrays, or read from the store."""
        if not self.keep:
            return load(store.path, case, _p=p, _tab=tab)
        parts = self.step_parts
        ts = np.concatenate([a for a, _ in parts]) if parts else np.empty(0)
        ys = np.concatenate([b for _, b in parts]) if parts else np.empty((0, self.n_state))
        return make_result(store, case, self.all_t[:k_out], self.all_y[:k_out], ts, ys, p, tab)
