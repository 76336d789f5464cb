"""The zarr (v3) result store of a run: chunked appends, the run's record, resume state.

A store opens in any zarr v3 reader, and with ``xarray.open_zarr(path)`` as a Dataset with named
dimensions and CF-style units. Layout of a store directory::

    zarr.json        group attributes: "frbfast_run" (the record below) and CF globals
                     (Conventions, title, source, history); consolidated metadata
    time/            output times (s), dims (time,)
    y/               states at those times, dims (time, state); units per state in state_units
    state/           names of the state components, dims (state,)
    state_units/     their units (m, m/s, rad/s), dims (state,)
    step_time/       times of the integrator's accepted steps (s), dims (step,)
    y_step/          states at those steps, dims (step, state): the trajectory the integrator
                     accepted, from which the film outputs (pressures, forces) are computed

The record ("frbfast_run"): kind, case (name), case_toml (every parameter of the case, as TOML
that rebuilds it; null for a rotor given only as matrices), formulation, settings (film method,
tolerances, output interval), fingerprint (of the packed parameters and settings),
frbfast_version, tables_checksum, state_names, layout, status ("running", "complete",
"interrupted", "failed"), message, t_reached (s), stats (integrator counters by name) and
resume: the integrator state after the last chunk recorded and the row counts k_out (outputs)
and k_step (step points) there.

Each chunk is appended (arrays resized, then written) before the record is updated and the
metadata consolidated, so the record and the consolidated metadata always describe complete
rows only. Rows beyond the recorded counts (a process killed between a resize and the next
record) are never read: :meth:`RunStore.read` and :meth:`RunStore.read_steps` stop at the
recorded counts, and readers of the consolidated metadata (xarray) see the recorded shape.

Every chunk of the row arrays carries its CRC-32C checksum (zarr's ``crc32c`` codec, checked on
every read): a damaged chunk, a missing one or one cut short is reported as a
:class:`StoreError` naming the array and its rows, never read as data. One process writes a store
at a time (:mod:`frbfast.store_lock`); a store whose record says "running" while no process holds
its lock reads as "interrupted" (its writer was killed), with the time of its last record
("updated_utc").
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .store_lock import utc_now, writer_alive

ATTR = "frbfast_run"
FORMAT_VERSION = 4  # 3: checksummed chunks; 4: the packed films hold the end seal (older fingerprints differ)
ROW_ARRAYS = (("time", "y"), ("step_time", "y_step"))
ARRAYS = ("time", "y", "state", "state_units", "step_time", "y_step")


class StoreError(RuntimeError):
    """A result store is missing, unreadable, damaged, locked by another writer, or belongs to another run."""


class StoreWarning(UserWarning):
    """Something about a result store the user should know that does not stop the run (a lock taken
    over from a writer that is gone)."""


def _checksummed():
    import zarr

    return [zarr.codecs.Crc32cCodec()]


def _zarr_open(path, mode):
    import zarr

    # never from consolidated metadata: it lags the arrays by one chunk while a run is written
    return zarr.open_group(str(path), mode=mode, zarr_format=3, use_consolidated=False)


class RunStore:
    """Append-only store of one run's outputs and step points, with its record."""

    def __init__(self, group, path):
        self._g = group
        self.path = Path(path)

    @classmethod
    def create(cls, path, state_names, state_units, meta, chunk):
        """A new store at ``path`` (replacing one there) for states named ``state_names``."""
        p = Path(path)
        if p.exists() and not p.is_dir():
            raise StoreError(f"{str(p)!r} exists and is not a directory: cannot hold a result store")
        g = _zarr_open(p, "w")
        n_state = len(state_names)
        # uncompressed: zarr's default zstd shrank run-up states by 3 % (their mantissas are
        # noise) for 40 % more write time, in a thread that shares the machine with the integrator;
        # a CRC-32C checksum per chunk instead
        a = g.create_array(
            "time", shape=(0,), chunks=(chunk,), dtype="float64", compressors=_checksummed(), dimension_names=["time"]
        )
        a.attrs.update(units="s", long_name="output time", standard_name="time")
        a = g.create_array(
            "y",
            shape=(0, n_state),
            chunks=(chunk, n_state),
            dtype="float64",
            compressors=_checksummed(),
            dimension_names=["time", "state"],
        )
        a.attrs.update(
            long_name="state at the output times (dense output of the integrator)",
            units_by_state="state_units",
            coordinates="state_units",
        )
        a = g.create_array(
            "step_time", shape=(0,), chunks=(chunk,), dtype="float64", compressors=_checksummed(), dimension_names=["step"]
        )
        a.attrs.update(units="s", long_name="time of an accepted integrator step")
        a = g.create_array(
            "y_step",
            shape=(0, n_state),
            chunks=(chunk, n_state),
            dtype="float64",
            compressors=_checksummed(),
            dimension_names=["step", "state"],
        )
        a.attrs.update(
            long_name="state at the accepted integrator steps", units_by_state="state_units", coordinates="state_units step_time"
        )
        a = g.create_array("state", shape=(n_state,), dtype=str, dimension_names=["state"])
        a[:] = np.array(list(state_names), dtype=str)
        a.attrs.update(long_name="state component")
        a = g.create_array("state_units", shape=(n_state,), dtype=str, dimension_names=["state"])
        a[:] = np.array(list(state_units), dtype=str)
        a.attrs.update(long_name="unit of each state component")
        g.attrs.update(
            {
                "Conventions": "CF-1.10",
                "title": f"frbfast {meta.get('kind', 'run')} of {meta.get('case', '?')!r}",
                "source": f"frbfast {meta.get('frbfast_version', '?')}",
                ATTR: jsonable(dict(meta, format_version=FORMAT_VERSION, updated_utc=utc_now())),
            }
        )
        store = cls(g, p)
        store._consolidate()
        return store

    @classmethod
    def open(cls, path, mode="r"):
        p = Path(path)
        if not (p / "zarr.json").exists():
            raise StoreError(f"no result store at {str(p)!r}")
        try:
            g = _zarr_open(p, mode)
        except Exception as exc:  # noqa: BLE001 - any unreadable store is reported the same way
            raise StoreError(f"{str(p)!r}: not a readable zarr v3 store ({type(exc).__name__}: {exc})") from None
        if ATTR not in g.attrs:
            raise StoreError(f"{str(p)!r} is a zarr store but not a frbfast run")
        m = dict(g.attrs[ATTR])
        if m.get("format_version") != FORMAT_VERSION:
            raise StoreError(
                f"{str(p)!r} was written by an older frbfast (store format "
                f"{m.get('format_version', 1)}, this frbfast reads {FORMAT_VERSION}); "
                "run it again to read it here"
            )
        for a in ARRAYS:
            try:
                g[a]
            except KeyError:
                raise StoreError(f"{str(p)!r}: its array {a!r} is missing; the store is damaged: run the case again") from None
            except Exception as exc:  # noqa: BLE001 - unreadable array metadata (zarr.json)
                raise StoreError(
                    f"{str(p)!r}: its array {a!r} cannot be read ({type(exc).__name__}: {exc}); "
                    "the store is damaged: run the case again"
                ) from None
        store = cls(g, p)
        if mode == "r" and m.get("status") == "running":
            store._writer_gone = not writer_alive(p)
        return store

    _writer_gone = False

    @property
    def meta(self):
        """The run's record; a "running" store whose writer is gone reads as "interrupted"."""
        m = dict(self._g.attrs[ATTR])
        if self._writer_gone:
            m["status"] = "interrupted"
            m["message"] = (
                f"its writer stopped without a word (killed, or its machine went down) after the last "
                f"record, at {m.get('updated_utc', '?')}, t = {float(m.get('t_reached', 0.0)):.6g} s; "
                "resume with runup(case, out=..., resume=True) or frbfast runup --resume"
            )
        return m

    def update(self, **fields):
        """Update the record (and the consolidated metadata with it)."""
        m = dict(self._g.attrs[ATTR])
        m.update(jsonable(fields), updated_utc=utc_now())
        self._g.attrs[ATTR] = m
        self._consolidate()

    def _consolidate(self):
        import warnings

        import zarr

        with warnings.catch_warnings():  # zarr says consolidated metadata is not in the v3 spec yet
            warnings.simplefilter("ignore")
            zarr.consolidate_metadata(str(self.path), zarr_format=3)

    def _append(self, names, t, y):
        if len(t) == 0:
            return
        # every chunk written as it is: zarr's default compares each chunk with the fill value
        # first, to leave chunks of zeros out (a run-up's chunks never are)
        zt, zy = (self._g[k].with_config({"write_empty_chunks": True}) for k in names)
        n = zt.shape[0]
        zt.resize((n + len(t),))
        zy.resize((n + len(t), zy.shape[1]))
        zt[n:] = t
        zy[n:] = y

    def append(self, t, y):
        """Append outputs (t: (m,), y: (m, n_state))."""
        self._append(("time", "y"), t, y)

    def append_steps(self, t, y):
        """Append accepted step points (t: (m,), y: (m, n_state))."""
        self._append(("step_time", "y_step"), t, y)

    def truncate(self, n, n_step):
        """Drop outputs beyond the first n and step points beyond the first n_step (rows written
        after the last recorded resume point)."""
        for names, k in ((("time", "y"), n), (("step_time", "y_step"), n_step)):
            zt, zy = self._g[names[0]], self._g[names[1]]
            if zt.shape[0] > k:
                zt.resize((k,))
                zy.resize((k, zy.shape[1]))

    def recorded(self):
        """(outputs, step points) that the record vouches for."""
        rs = self.meta.get("resume") or {}
        return int(rs.get("k_out", 0)), int(rs.get("k_step", 0))

    def __len__(self):
        return self.recorded()[0]

    def read(self, start=0, stop=None):
        """(t, y) of outputs [start, stop), never beyond the recorded rows; StoreError if a chunk there is
        missing or damaged."""
        n = self.recorded()[0]
        stop = n if stop is None else min(stop, n)
        return self._rows("time", start, stop), self._rows("y", start, stop)

    def read_steps(self):
        """(t, y) of the recorded step points (checked as :meth:`read`)."""
        k = self.recorded()[1]
        return self._rows("step_time", 0, k), self._rows("y_step", 0, k)

    def verify(self):
        """Check every recorded row of every row array against its chunk's checksum; StoreError naming
        the first damaged or missing chunk."""
        n, k = self.recorded()
        for (a, b), m in zip(ROW_ARRAYS, (n, k)):
            for name in (a, b):
                c = self._g[name].chunks[0]
                for lo in range(0, m, c):
                    self._rows(name, lo, min(lo + c, m))

    def _rows(self, name, start, stop):
        """Rows [start, stop) of one row array, each chunk they touch present and intact."""
        arr = self._g[name]
        start = max(int(start), 0)
        if stop <= start:
            return np.asarray(arr[0:0])
        c = arr.chunks[0]
        for i in range(start // c, (stop - 1) // c + 1):
            key = arr.metadata.encode_chunk_key((i,) + (0,) * (arr.ndim - 1))
            if not (self.path / name / key).is_file():
                raise StoreError(
                    f"store {str(self.path)!r}: array {name!r} rows {i * c}-{(i + 1) * c - 1} are "
                    f"missing (chunk file {name}/{key} is gone); the store is damaged: run the case "
                    "again, or resume it from an intact copy"
                )
        try:
            return np.asarray(arr[start:stop])
        except (ValueError, OSError) as exc:
            raise StoreError(
                f"store {str(self.path)!r}: array {name!r}, rows {start}-{stop - 1}: "
                f"{self._damage(name, start, stop) or exc}; the store is damaged: run the case "
                "again, or resume it from an intact copy"
            ) from None

    def _damage(self, name, start, stop):
        """Which chunk of rows [start, stop) fails its checksum (or cannot be decoded), as words."""
        arr = self._g[name]
        c = arr.chunks[0]
        for i in range(start // c, (stop - 1) // c + 1):
            try:
                arr[i * c : min((i + 1) * c, arr.shape[0])]
            except (ValueError, OSError):
                return f"chunk {i} (rows {i * c}-{(i + 1) * c - 1}) fails its checksum or is cut short"
        return None


def fingerprint(p, settings):
    """SHA-256 of a run's packed parameters and integrator settings: what makes two runs the same."""
    import hashlib

    h = hashlib.sha256(np.ascontiguousarray(p).tobytes())
    h.update(repr(sorted(settings.items())).encode())
    return h.hexdigest()


def jsonable(obj):
    """``obj`` as the JSON values it is stored as (numpy arrays and scalars as lists and numbers): what a
    record holds, so that a value can be compared with a stored one."""
    return json.loads(json.dumps(obj, default=_default))


def _default(o):
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")
