"""The zarr (v3) result store of a run: chunked appends, metadata, resume state.

Layout of a store directory::

    zarr.json            group attributes "frbfast_run": case, formulation, integrator settings,
                         status ("running", "complete", "interrupted", "failed"), message, the
                         time reached, and the resume state after the last chunk written
    t/                   output times (s), shape (n,)
    y/                   states at those times, shape (n, n_state)

Each chunk of outputs is appended (arrays resized, then written) before the attributes are
updated, so a store read at any moment is consistent up to its last completed chunk.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

ATTR = "frbfast_run"


class StoreError(RuntimeError):
    """A result store is missing, unreadable, or belongs to another run."""


class RunStore:
    """Append-only store of one run's outputs."""

    def __init__(self, group, path):
        self._g = group
        self.path = Path(path)

    @classmethod
    def create(cls, path, n_state, meta, chunk):
        import zarr
        g = zarr.open_group(str(path), mode="w", zarr_format=3)
        # uncompressed: zarr's default zstd shrank run-up states by 3 % (their mantissas are
        # noise) for 40 % more write time, in a thread that shares the machine with the integrator
        g.create_array("t", shape=(0,), chunks=(chunk,), dtype="float64", compressors=None)
        g.create_array("y", shape=(0, n_state), chunks=(chunk, n_state), dtype="float64", compressors=None)
        g.attrs[ATTR] = _jsonable(meta)
        return cls(g, path)

    @classmethod
    def open(cls, path, mode="r"):
        import zarr
        p = Path(path)
        if not (p / "zarr.json").exists():
            raise StoreError(f"no result store at {str(p)!r}")
        g = zarr.open_group(str(p), mode=mode)
        if ATTR not in g.attrs:
            raise StoreError(f"{str(p)!r} is a zarr store but not a frbfast run")
        return cls(g, p)

    @property
    def meta(self):
        return dict(self._g.attrs[ATTR])

    def update(self, **fields):
        m = self.meta
        m.update(_jsonable(fields))
        self._g.attrs[ATTR] = m

    def append(self, t, y):
        """Append outputs (t: (m,), y: (m, n_state))."""
        if len(t) == 0:
            return
        zt, zy = self._g["t"], self._g["y"]
        n = zt.shape[0]
        zt.resize((n + len(t),))
        zy.resize((n + len(t), zy.shape[1]))
        zt[n:] = t
        zy[n:] = y

    def truncate(self, n):
        """Drop outputs beyond the first n (a chunk written after the last recorded resume point)."""
        zt, zy = self._g["t"], self._g["y"]
        if zt.shape[0] > n:
            zt.resize((n,))
            zy.resize((n, zy.shape[1]))

    def __len__(self):
        return int(self._g["t"].shape[0])

    def read(self, start=0, stop=None):
        """(t, y) of outputs [start, stop)."""
        return np.asarray(self._g["t"][start:stop]), np.asarray(self._g["y"][start:stop])


def _jsonable(obj):
    return json.loads(json.dumps(obj, default=_default))


def _default(o):
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")
