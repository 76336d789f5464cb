"""Running a sweep's runs on Dask: an embedded LocalCluster or a cluster at an address; the rows
written as they arrive; a restarted sweep skips finished runs."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from .. import params
from .run import run_one
from .spec import SweepSpec, load_spec
from .table import write_table

@dataclass
class SweepResult:
    spec: SweepSpec
    rows: list
    out: str
    executed: int


SCHEDULER_PROTOCOLS = ("tcp", "tls", "inproc", "ucx", "ws", "wss")
SCHEDULER_TIMEOUT_S = 10.0


class SchedulerError(RuntimeError):
    """The Dask scheduler at the given address could not be reached."""


def check_scheduler_address(address):
    """Refuse a scheduler address that is not ``protocol://host:port`` (ParameterError)."""
    import re
    m = re.fullmatch(r"([a-z]+)://(\[[0-9a-fA-F:]+\]|[A-Za-z0-9_.\-]+):(\d{1,5})", str(address))
    if not m or m.group(1) not in SCHEDULER_PROTOCOLS or not 0 < int(m.group(3)) < 65536:
        raise params.ParameterError(f"scheduler = {address!r}: expected PROTOCOL://HOST:PORT with PROTOCOL one of "
                               f"{', '.join(SCHEDULER_PROTOCOLS)} and PORT 1 .. 65535 (e.g. tcp://10.0.0.5:8786)")
    return address


def _connect(address):
    from dask.distributed import Client
    check_scheduler_address(address)
    try:
        return Client(address, timeout=SCHEDULER_TIMEOUT_S)
    except (OSError, TimeoutError) as exc:
        raise SchedulerError(f"no Dask scheduler answered at {address} within {SCHEDULER_TIMEOUT_S:g} s "
                             f"({type(exc).__name__}); start one with `dask scheduler` or leave out --scheduler "
                             "for a local cluster") from None


def sweep(spec, out, scheduler=None, n_workers=2, retries=2, progress=True):
    """Run every pending run of ``spec`` on Dask; returns a :class:`SweepResult` (rows by index)."""
    from dask.distributed import Client, LocalCluster, as_completed
    if not isinstance(spec, SweepSpec):
        spec = load_spec(spec)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    n_workers = params.check_int("n_workers", n_workers, lo=1)
    done = _existing_rows(spec, out)
    pending = [r for r in spec.runs if r.run_id not in done]
    rows = dict(done)
    if pending:
        cluster = None
        if scheduler:
            client = _connect(scheduler)
        else:
            cluster = LocalCluster(n_workers=min(n_workers, len(pending)), threads_per_worker=1, processes=True,
                                   host="127.0.0.1", dashboard_address=None)
            client = Client(cluster)
        try:
            futs = [client.submit(run_one, r, str(out), spec.whirl_hz, spec.parameters, spec.base_values,
                                  key=f"frbfast-{spec.name}-{r.run_id}", retries=retries, pure=False)
                    for r in pending]
            for k, (_, row) in enumerate(as_completed(futs, with_results=True)):
                rows[row["run_id"]] = row
                write_table(spec, [rows[r.run_id] for r in spec.runs if r.run_id in rows], out)
                if progress:
                    print(f"[{len(rows)}/{len(spec.runs)}] {row['name']}: {row['status']}"
                          f"{' - ' + row['error'] if row['error'] else ''} ({row['wall_time_s']:.1f} s)", flush=True)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    ordered = [rows[r.run_id] for r in spec.runs]
    write_table(spec, ordered, out)
    return SweepResult(spec=spec, rows=ordered, out=str(out), executed=len(pending))


def _existing_rows(spec, out):
    rows = {}
    for r in spec.runs:
        f = out / "runs" / r.run_id / "row.json"
        if f.exists():
            try:
                rows[r.run_id] = json.loads(f.read_text())
            except json.JSONDecodeError:
                pass                        # a row being written when the sweep stopped: run again
    return rows
