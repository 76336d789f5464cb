"""Compiled stiff integrators; they know only f(t, y) (and a monitor), nothing of bearings."""
