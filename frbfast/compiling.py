"""Say what numba compiles while it compiles.

A model's first run compiles its kernels (once: numba's cache serves every later run, in this process
or another), which takes seconds to a minute. Inside :func:`notice` every compilation that numba
actually performs (a kernel loaded from the cache is not one) is announced on a stream with what it is
for and a running clock, so that a command never sits silent while it compiles:

    compiling the point-mass model (first run only; cached for later runs) ... 12 s, 41 functions

On a terminal the line is rewritten twice a second; elsewhere (a log, a pipe) the line is written once
and a dot follows every 2 s. The label is the open :func:`stage`'s, else it comes from the package
module of the outermost function being compiled (:data:`LABELS`).
"""

from __future__ import annotations

import contextlib
import functools
import gc
import sys
import threading
import time

from numba.core import event

# outermost compiled function's module prefix -> what a user is told is compiling (first match wins)
LABELS = (
    ("frbfast.integrate", "the integrator"),
    ("frbfast.models.point_mass_thermal", "the thermal point-mass model"),
    ("frbfast.models.point_mass", "the point-mass model"),
    ("frbfast.models.rotor_frb_thermal", "the thermal rotor model"),
    ("frbfast.models.rotor_frb", "the rotor model"),
    ("frbfast.models", "the bearing models"),
    ("frbfast.film.finite_kernel", "the finite-film kernels"),
    ("frbfast.film.finite_tables", "the finite-film kernels"),
    ("frbfast.film", "the film kernels"),
    ("frbfast", "frbfast's kernels"),
)
TICK_S = 0.5  # terminal: the line is rewritten this often
DOT_S = 2.0  # elsewhere: a dot this often
SHOW_AFTER_S = 1.0  # a compilation shorter than this is not announced


def label_of(module):
    """What a user is told is compiling when the outermost function compiled is in ``module``."""
    for prefix, label in LABELS:
        if module == prefix or module.startswith(prefix + "."):
            return label
    return "numba kernels"


class _Announcer(event.Listener):
    """The one listener (numba's events are global): it writes only while some :func:`notice` is open."""

    def __init__(self):
        self.lock = threading.Lock()
        self.streams = []  # the open notices' streams; the innermost writes
        self.stages = []  # labels of the open stages; the innermost names what compiles
        self.depth = 0  # nesting of the compilations in progress
        self.line = None  # the open line: [label, start s, functions, dots written, shown]
        self.thread = None
        self.hooks = []  # [callback, called] of the open when_compiling blocks
        self.collect = 0  # open collecting() blocks

    # ---- numba's events (on the compiling thread)
    def on_start(self, ev):
        due = []
        with self.lock:
            self.depth += 1
            if self.depth == 1:
                for h in self.hooks:
                    if not h[1]:
                        h[1] = True
                        due.append(h[0])
        for callback in due:
            callback()
        with self.lock:
            if not self.streams:
                return
            if self.depth == 1:
                if self.stages:
                    label = self.stages[-1]
                else:
                    fn = getattr(ev.data.get("dispatcher"), "py_func", None)
                    label = label_of(getattr(fn, "__module__", "") or "")
                if self.line is not None and self.line[0] != label:
                    self._close()
                if self.line is None:  # written once it has lasted SHOW_AFTER_S (a blink says nothing)
                    self.line = [label, time.perf_counter(), 0, 0, False]
                    self._ensure_thread()
            if self.line is not None:
                self.line[2] += 1

    def on_end(self, ev):
        with self.lock:
            self.depth = max(self.depth - 1, 0)
            outermost = self.depth == 0
            if outermost and not self.stages and self.line is not None:
                self._close()
            collect = outermost and self.collect > 0
        if collect:
            gc.collect()

    # ---- the ticker (its own thread: numba's LLVM work releases the GIL)
    def _ensure_thread(self):
        if self.thread is None or not self.thread.is_alive():
            self.thread = threading.Thread(target=self._tick, name="frbfast-compile-notice", daemon=True)
            self.thread.start()

    def _tick(self):
        while True:
            time.sleep(TICK_S)
            with self.lock:
                if self.line is None:
                    if not self.streams:
                        return
                    continue
                now = time.perf_counter()
                if not self.line[4]:
                    if now - self.line[1] >= SHOW_AFTER_S:
                        self.line[4] = True
                        self._write(
                            self._text(now)
                            if self._tty()
                            else f"compiling {self.line[0]} (first run only; cached for later runs) ..."
                        )
                elif self._tty():
                    self._write("\r" + self._text(now))
                elif now - self.line[1] >= DOT_S * (self.line[3] + 1):
                    self.line[3] += 1
                    self._write(".")

    def _text(self, now):
        label, t0, n = self.line[0], self.line[1], self.line[2]
        return (
            f"compiling {label} (first run only; cached for later runs) ... {now - t0:.0f} s, {n} function{'s' if n != 1 else ''}"
        )

    def _close(self):
        if not self.line[4]:  # over before it was shown: nothing to say
            self.line = None
            return
        label, t0, n = self.line[0], self.line[1], self.line[2]
        took = time.perf_counter() - t0
        what = f"{n} function{'s' if n != 1 else ''}"
        self._write(
            f"\rcompiled {label} in {took:.1f} s ({what})\033[K\n" if self._tty() else f" done in {took:.1f} s ({what})\n"
        )
        self.line = None

    def _stream(self):
        return self.streams[-1] if self.streams else None

    def _tty(self):
        s = self._stream()
        return bool(s is not None and getattr(s, "isatty", lambda: False)())

    def _write(self, text):
        s = self._stream()
        if s is None:
            return
        try:
            s.write(text)
            s.flush()
        except (OSError, ValueError):  # a closed stream never stops the run
            pass

    def close_line(self):
        with self.lock:
            if self.line is not None:
                self._close()


_ANNOUNCER = _Announcer()
event.register("numba:compile", _ANNOUNCER)


@contextlib.contextmanager
def notice(stream=None, enabled=True):
    """Announce on ``stream`` (default: standard error) every compilation numba performs inside this
    block. Nested blocks write to the innermost stream; ``enabled=False`` announces nothing."""
    if not enabled:
        yield
        return
    stream = sys.stderr if stream is None else stream
    with _ANNOUNCER.lock:
        _ANNOUNCER.streams.append(stream)
    try:
        yield
    finally:
        _ANNOUNCER.close_line()
        with _ANNOUNCER.lock:
            _ANNOUNCER.streams.remove(stream)


@contextlib.contextmanager
def stage(label):
    """Inside this block, whatever numba compiles is announced as ``label`` on one line (e.g. "the
    point-mass model and the integrator": the several functions a model needs, as one step)."""
    with _ANNOUNCER.lock:
        _ANNOUNCER.stages.append(label)
    try:
        yield
    finally:
        with _ANNOUNCER.lock:
            _ANNOUNCER.stages.pop()
        _ANNOUNCER.close_line()


@contextlib.contextmanager
def when_compiling(callback):
    """Call ``callback()`` once, when numba first compiles something inside this block (never, where
    everything comes from the cache)."""
    hook = [callback, False]
    with _ANNOUNCER.lock:
        _ANNOUNCER.hooks.append(hook)
    try:
        yield
    finally:
        with _ANNOUNCER.lock:
            _ANNOUNCER.hooks.remove(hook)


@contextlib.contextmanager
def collecting():
    """Inside this block, collect Python's garbage as soon as each outermost compilation ends.

    A compilation leaves its intermediate representation (numba's IR, type maps, LLVM modules) in
    reference cycles, which Python's cyclic collector frees only now and then; collected at once, the
    memory is reused by the next compilation instead of adding to a first run's peak. Costs about
    0.15 s per compiled function and nothing where everything comes from the cache."""
    with _ANNOUNCER.lock:
        _ANNOUNCER.collect += 1
    try:
        yield
    finally:
        with _ANNOUNCER.lock:
            _ANNOUNCER.collect -= 1


def announced(fn):
    """Decorate a function whose keyword ``progress`` (default True) also announces what it compiles."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with notice(enabled=bool(kwargs.get("progress", True))):
            return fn(*args, **kwargs)

    return wrapper
