"""Running a sweep's runs on Dask: an embedded LocalCluster or a cluster at an address; the rows
written as they arrive; a restarted sweep skips finished runs."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from .. import cluster, compiling, params
from .run import run_one
from .spec import SweepSpec, load_spec
from .table import write_table


@dataclass
class SweepResult:
    spec: SweepSpec
    rows: list
    out: str
    executed: int


SCHEDULER_PROTOCOLS, SCHEDULER_TIMEOUT_S = cluster.SCHEDULER_PROTOCOLS, cluster.SCHEDULER_TIMEOUT_S
SchedulerError, check_scheduler_address = cluster.SchedulerError, cluster.check_scheduler_address


def storage_bytes(runs):
    """The bytes the stores of ``runs`` will hold at least: each run's :func:`frbfast.run_start.output_bytes`. A
    run whose case does not build is left out (it fails as its own row)."""
    from ..models import registry
    from ..run_start import output_bytes

    total = 0.0
    for run in runs:
        try:
            model = registry.model_for(run.case())
        except (params.ParameterError, RuntimeError):
            continue
        dt = run.dt if run.dt is not None else model.case.run.output_dt
        t_end = run.t_end if run.t_end is not None else model.case.run.duration
        total += output_bytes(t_end, dt, len(model.state_names))
    return total


def _check_room(runs, out):
    """Refuse a sweep whose stores would not fit on the disk of ``out`` (before any run starts)."""
    import shutil

    need = storage_bytes(runs)
    free = shutil.disk_usage(out).free
    if need > free:
        raise params.ParameterError(
            f"sweep: its {len(runs)} runs' stores need about {need / 2**30:,.1f} GiB, the "
            f"disk of {str(out)!r} has {free / 2**30:,.1f} GiB free; fewer runs, a larger "
            "dt or a shorter t_end"
        )


def sweep(spec, out, scheduler=None, n_workers=2, retries=2, progress=True):
    """Run every pending run of ``spec`` on Dask; returns a :class:`SweepResult` (rows by index)."""
    from dask.distributed import as_completed

    if not isinstance(spec, SweepSpec):
        spec = load_spec(spec)
    out = Path(out).resolve()  # absolute: a worker may run in another directory
    out.mkdir(parents=True, exist_ok=True)
    n_workers = params.check_int("n_workers", n_workers, lo=1)
    done = _existing_rows(spec, out)
    pending = [r for r in spec.runs if r.run_id not in done]
    _check_room(pending, out)
    rows = dict(done)
    if pending and scheduler is None:
        compile_first(pending, progress)
    if pending:
        with cluster.client(scheduler, min(n_workers, len(pending))) as client:
            futs = [
                client.submit(
                    run_one,
                    r,
                    str(out),
                    spec.whirl_hz,
                    spec.parameters,
                    spec.base_values,
                    key=f"frbfast-{spec.name}-{r.run_id}",
                    retries=retries,
                    pure=False,
                )
                for r in pending
            ]
            for _, row in as_completed(futs, with_results=True):
                rows[row["run_id"]] = row
                write_table(spec, [rows[r.run_id] for r in spec.runs if r.run_id in rows], out)
                if progress:
                    print(
                        f"[{len(rows)}/{len(spec.runs)}] {row['name']}: {row['status']}"
                        f"{' - ' + row['error'] if row['error'] else ''} ({row['wall_time_s']:.1f} s)",
                        flush=True,
                    )
    ordered = [rows[r.run_id] for r in spec.runs]
    write_table(spec, ordered, out)
    return SweepResult(spec=spec, rows=ordered, out=str(out), executed=len(pending))


def compile_first(runs, progress=True):
    """Compile, in this process, the kernels every kind of run among ``runs`` needs (one short run-up per
    model and film), so that the workers of a local cluster load them from numba's cache instead of each
    compiling them at once: the workers inherit this process's environment, hence its NUMBA_CACHE_DIR.
    A worker on another machine shares the compiled kernels only through a cache directory on a shared
    file system given as NUMBA_CACHE_DIR to the workers and to this process (and the same CPU: numba keys
    its cache by it). A run that fails here is left to fail, and be reported, as itself."""
    from .. import runup as ru
    from ..models import registry

    seen = set()
    for run in runs:
        try:
            case = run.case()
            model = registry.model_for(case)
            c = model.case
            key = (model.name, run.film or c.run.film, c.options.film_model)
            if key in seen:
                continue
            seen.add(key)
            with compiling.notice(enabled=progress):
                ru.compile_for(c, film=run.film, dt=run.dt)
        except (params.ParameterError, RuntimeError):
            continue


def _existing_rows(spec, out):
    rows = {}
    for r in spec.runs:
        f = out / "runs" / r.run_id / "row.json"
        if f.exists():
            try:
                rows[r.run_id] = json.loads(f.read_text())
            except json.JSONDecodeError:
                pass  # a row being written when the sweep stopped: run again
    return rows
