"""The checks every input passes before any compiled code runs: each raises :class:`ParameterError`
naming the parameter, the value and what is allowed (numbers, integers, booleans, choices, directories
and text files), and the warnings of settings that leave results unconverged or runs that crawl."""

from __future__ import annotations

import math
import numbers

import numpy as np


class ParameterError(ValueError):
    """A parameter outside its allowed range (the message names it, its value and the range)."""


def is_number(value):
    """True for an int or float (numpy's too); False for bool, str and everything else."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _plain(value):
    """A numpy scalar as the Python number it holds (so that messages show 1.0, not np.float64(1.0))."""
    return value.item() if isinstance(value, np.generic) else value


def check_real(name, value, *, unit="", lo=None, hi=None, lo_open=True, hi_open=False):
    """Return float(value) or raise ParameterError if it is not a finite number in range.

    A number must be given as one: a string ("15e-6") or a boolean (true) is refused, not
    converted, so a quoted value in a case file never passes as a number.
    """
    value = _plain(value)
    if not is_number(value):
        raise ParameterError(f"{name} = {value!r}: must be a number{_unit(unit)}, not {type(value).__name__}")
    v = float(value)
    rng = _range_text(lo, hi, lo_open, hi_open, unit)
    if not math.isfinite(v):
        raise ParameterError(f"{name} = {v!r}: must be a finite number{rng}")
    if lo is not None and (v < lo or (lo_open and v == lo)):
        raise ParameterError(f"{name} = {v!r}{_unit(unit)}: allowed{rng}")
    if hi is not None and (v > hi or (hi_open and v == hi)):
        raise ParameterError(f"{name} = {v!r}{_unit(unit)}: allowed{rng}")
    return v


def check_int(name, value, *, lo=None, hi=None):
    """Return int(value) or raise ParameterError unless it is a whole number in [lo, hi].

    An integral float (8.0) is taken; 2.7, a string or a boolean is refused, never rounded.
    """
    value = _plain(value)
    if not is_number(value) or not math.isfinite(float(value)) or float(value) != math.floor(float(value)):
        raise ParameterError(f"{name} = {value!r}: must be a whole number" + _range_text(lo, hi, False, False, ""))
    v = int(value)
    if (lo is not None and v < lo) or (hi is not None and v > hi):
        raise ParameterError(f"{name} = {v!r}: allowed{_range_text(lo, hi, False, False, '')}")
    return v


def check_bool(name, value):
    """Return value if it is a boolean (true or false), else raise ParameterError (no "yes", 1 or "no")."""
    if not isinstance(value, (bool, np.bool_)):
        raise ParameterError(f"{name} = {value!r}: allowed true or false")
    return bool(value)


def make_directory(name, value, *, parent_only=False):
    """Path(value), created as a directory (with ``parent_only`` only its parent, for a store the
    caller creates itself), or ParameterError naming ``name`` if it is a file, lies under a file or
    cannot be created."""
    import os
    from pathlib import Path

    if not isinstance(value, (str, os.PathLike)) or not str(value).strip():
        raise ParameterError(f"{name} = {value!r}: give a directory path")
    p = Path(value)
    for q in (p, *p.parents):
        if q.exists():
            if not q.is_dir():
                raise ParameterError(f"{name} = {str(value)!r}: {str(q)!r} is a file, not a directory")
            break
    try:
        (p.parent if parent_only else p).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ParameterError(f"{name} = {str(value)!r}: cannot create the directory ({exc.strerror})") from None
    target = p.parent if parent_only else p
    if not os.access(target, os.W_OK | os.X_OK):
        raise ParameterError(f"{name} = {str(value)!r}: {str(target)!r} is not writable (give a directory you can write to)")
    return p


def read_text(path, what, give):
    """The text of the file at ``path`` (UTF-8; a byte-order mark is read, not kept); ParameterError naming
    ``what`` and the file where it is a directory (``give``: what to give instead), not UTF-8 or unreadable."""
    from pathlib import Path

    p = Path(path)
    if p.is_dir():
        raise ParameterError(f"{what} {str(path)!r} is a directory; give {give}")
    try:
        return p.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ParameterError(
            f"{what} {str(path)!r}: not UTF-8 text (byte {exc.start}: "
            f"{exc.object[exc.start : exc.start + 1]!r}); save it as UTF-8"
        ) from None
    except OSError as exc:
        raise ParameterError(f"{what} {str(path)!r}: cannot be read ({exc.strerror or exc})") from None


def safe_file_name(text):
    """``text`` with every character but letters, digits, "-", "_" and "." replaced by "_" (a case
    name such as "file:section/part" as part of a file name)."""
    import re

    return re.sub(r"[^A-Za-z0-9._-]", "_", str(text))


def check_choice(name, value, choices):
    value = _plain(value)
    if not isinstance(value, (str, int, float, bool, type(None))) or value not in choices:
        raise ParameterError(f"{name} = {value!r}: allowed values are {', '.join(map(repr, choices))}")
    return value


def _unit(unit):
    return f" {unit}" if unit else ""


def _range_text(lo, hi, lo_open, hi_open, unit):
    parts = []
    if lo is not None:
        parts.append(f"{'>' if lo_open else '>='} {lo:g}")
    if hi is not None:
        parts.append(f"{'<' if hi_open else '<='} {hi:g}")
    return (" " + " and ".join(parts) + _unit(unit)) if parts else ""


def positive(name, value, unit):
    return check_real(name, value, unit=unit, lo=0.0)


# ------------------------------------------------------------------------------------ films


class AccuracyWarning(UserWarning):
    """A setting that makes the run's numbers unreliable (it still runs)."""


class PaceWarning(UserWarning):
    """A run that advances so slowly that it would take hours more (it still runs)."""
