"""The ``frbfast`` command: a thin layer over the API (argument parsing and printing only), one module per
command (each with its ``register(sub)`` and ``run(args)``)."""

from __future__ import annotations

import argparse
import contextlib
import sys

from .. import params
from . import campbell, cases, common, compare, equilibrium, precompile, runup, sweep, tables, waterfall
from .precompile import COMPILE_MODELS  # noqa: F401

COMMANDS = (equilibrium, runup, compare, waterfall, tables, sweep, campbell, cases, precompile)


def build_parser():
    from .. import __version__

    ap = argparse.ArgumentParser(prog="frbfast", description="Floating ring bearing run-up simulation")
    ap.add_argument("--version", action="version", version=f"frbfast {__version__}")
    sub = ap.add_subparsers(dest="command", required=True)
    for command in COMMANDS:
        command.register(sub)
    return ap


def _return_freed_memory():
    """Ask glibc to give freed blocks of 256 kB and more back to the system at once (mmap) instead
    of keeping them for reuse: a run-up's analysis and plots make many full-length temporaries
    (7 MB each for the thesis run-up), which would otherwise stay resident. The command owns its
    process, so it may; the library never changes the allocator. No effect off glibc."""
    import ctypes
    import ctypes.util

    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        libc.mallopt(-3, 256 * 1024)  # M_MMAP_THRESHOLD (fixed: no dynamic growth)
        libc.mallopt(-1, 1024 * 1024)  # M_TRIM_THRESHOLD
    except (OSError, AttributeError):
        pass


def _negative_values_attached(argv):
    """``--dt -1e-5`` as ``--dt=-1e-5``: argparse takes a value that starts with "-" and is not a plain
    negative decimal for an option, and would answer "expected one argument"; attached, the value reaches
    the check that names what is allowed."""
    import re

    out = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if (
            a.startswith("--")
            and "=" not in a
            and i + 1 < len(argv)
            and re.fullmatch(r"-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?|-inf|-nan", argv[i + 1], flags=re.I)
        ):
            out.append(f"{a}={argv[i + 1]}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out


@contextlib.contextmanager
def _warnings_said_plainly():
    """The package's own warnings (a store lock taken over, a setting that leaves the numbers unconverged
    or a run outside the model's validity, a run that crawls) as one line each, "frbfast: warning: ...",
    instead of Python's file-and-line form."""
    import warnings
    from ..store import StoreWarning

    shown = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, (StoreWarning, params.AccuracyWarning, params.PaceWarning)):
            print(f"frbfast: warning: {message}", file=sys.stderr, flush=True)
        else:
            shown(message, category, filename, lineno, file, line)

    warnings.showwarning = show
    try:
        yield
    finally:
        warnings.showwarning = shown


def main(argv=None):
    if argv is None:  # a process of its own (the frbfast command), not a call
        _return_freed_memory()
    args = build_parser().parse_args(_negative_values_attached(sys.argv[1:] if argv is None else list(argv)))
    if getattr(args, "whirl_hz", 0) is None:
        args.whirl_hz = [1000.0]
    try:
        from ..compiling import notice

        with notice(sys.stderr, enabled=not getattr(args, "quiet", False)), _warnings_said_plainly():
            return args.func(args)  # (a first run says it compiles)
    except params.ParameterError as exc:
        common.remove_empty_created()
        print(f"frbfast: error: {exc}", file=sys.stderr)
        return 2
    except RuntimeError as exc:  # RunupError, StoreError, TableError, SchedulerError: said plainly
        print(f"frbfast: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # `frbfast ... | head`: the reader left; no traceback for that
        import os

        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # Python's own flush at exit would raise again
        return 141
    finally:
        common.CREATED.clear()
