"""Compiled stiff integrators; they know only f(t, y) (and a monitor), nothing of bearings."""

from .. import numba_cache  # noqa: F401  (numba's cache keyed on all of the package's source)
