"""Where a run-up starts: its store, new or the one of a run it continues (:mod:`frbfast.store`), with
what it records of the case, the settings and the film tables; where the store lives, and whether the
run's outputs fit the disk that holds it."""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import NamedTuple

import numpy as np

from . import __version__, params, run_resume
from .integrate import radau
from .models import registry
from .results import STAT_NAMES, state_unit
from .store import RunStore, fingerprint


class Start(NamedTuple):
    """Where the integration starts: the integrator's state, the model's state y, the outputs and step
    points already stored, the counters."""

    state: np.ndarray
    y: np.ndarray
    k_out: int
    k_step: int
    stats: np.ndarray


def open_store(out, model, p, s, resume):
    """The run's store and its :class:`Start`: a new store at the start, or the store of the run to
    continue (its fingerprint must be this run's; its rows beyond the last resume point cut off)."""
    case, names = model.case, model.state_names
    settings = s.record()
    fp = fingerprint(p, settings)
    if resume:
        store = RunStore.open(out, mode="r+")
        meta = store.meta
        record = dict(resume=meta["resume"], stats=meta["stats"])
        if meta.get("fingerprint") != fp:
            record = run_resume.extension_start(out, meta, settings, case, p, fp)
            store.update(settings=settings, fingerprint=fp, status="running", message="", **record)
        rs, stats = record["resume"], record["stats"]
        start = Start(
            np.array(rs["state"], float),
            np.array(rs["y"], float),
            int(rs["k_out"]),
            int(rs["k_step"]),
            np.array([stats[k] for k in STAT_NAMES], dtype=np.int64),
        )
        store.truncate(start.k_out, start.k_step)
        return store, start
    start = Start(radau.new_state(), np.zeros(len(names)), 0, 0, radau.new_stats())
    store = RunStore.create(
        out,
        names,
        [state_unit(n) for n in names],
        dict(
            kind="runup",
            case=case.name,
            **registry.case_record(case),
            formulation=case.describe(),
            settings=settings,
            fingerprint=fp,
            frbfast_version=__version__,
            **tables_record(s.film, case),
            state_names=list(names),
            layout=list(model.layout),
            status="running",
            message="",
            t_reached=0.0,
            resume=dict(state=start.state, y=start.y, k_out=0, k_step=0),
            stats=labelled(start.stats),
        ),
        s.chunk,
    )
    return store, start


def labelled(stats):
    return {k: int(v) for k, v in zip(STAT_NAMES, stats)}


def tables_record(method, case=None):
    """What the store records of the film tables a run used: the short table's checksum and accuracy
    check and, for finite films, each finite table's path, checksum and L/D per film."""
    if method != "table":
        return dict(tables_checksum=None, tables_accuracy=None, finite_tables=None)
    from .film import tables

    ok, worst = tables.accuracy()
    finite = None
    if case is not None and case.options.film_model == "finite":
        from .film import finite_tables, packing
        from .results import frb_geometries

        finite = []
        for g in frb_geometries(case):
            for side, ld in zip(("inner", "outer"), packing.length_ratios(g)):
                t = finite_tables.table_for(ld)
                finite.append(
                    {"film": side, "length_ratio": ld, "table": t.path, "checksum_sha256": t.attrs.get("checksum_sha256")}
                )
    return dict(
        tables_checksum=tables.load(accept_inaccurate=True).attrs.get("checksum_sha256"),
        tables_accuracy={
            "passes": ok,
            "largest_relative_error": worst,
            "tolerance": tables.ACCURACY_TOL,
            "samples": tables.LOAD_CHECK_SAMPLES,
        },
        finite_tables=finite,
    )


def store_path(out, case):
    """The store directory of a run: ``out`` (its parent created), or ``run.zarr`` in a new temporary
    directory (which then also holds the store's writer lock)."""
    if out is None:
        return Path(tempfile.mkdtemp(prefix=params.safe_file_name(f"frbfast-runup-{case.name}-"))) / "run.zarr"
    return params.make_directory("out", out, parent_only=True)


def output_bytes(t_end, dt, n_state):
    """The bytes a run's outputs take in its store at least: (t_end / dt + 2) rows of its n_state states and
    the time, 8 bytes each (a hard run's step points add up to as much again)."""
    return (t_end / dt + 2.0) * (n_state + 1) * 8.0


def check_room(out, t_end, dt, n_state):
    """Refuse a run whose outputs alone would not fit on the disk that holds ``out`` (:func:`output_bytes`,
    the estimate, in the message)."""
    import shutil

    need = output_bytes(t_end, dt, n_state)
    try:
        free = shutil.disk_usage(Path(out).parent).free
    except OSError:
        return
    if need > free:
        raise params.ParameterError(
            f"t_end = {t_end:g} s at dt = {dt:g} s: the run's outputs need about "
            f"{need / 2**30:,.1f} GiB ({t_end / dt:,.0f} rows of {n_state} states), the disk "
            f"of {str(Path(out).parent)!r} has {free / 2**30:,.1f} GiB free; a larger dt or "
            "a shorter run"
        )
