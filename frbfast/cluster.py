"""A Dask client for work split into tasks (sweeps, table builds): an embedded LocalCluster of
single-threaded worker processes on this machine, or a running cluster at a scheduler address."""

from __future__ import annotations

import contextlib
import re

from . import params

SCHEDULER_PROTOCOLS = ("tcp", "tls", "inproc", "ucx", "ws", "wss")
SCHEDULER_TIMEOUT_S = 10.0


class SchedulerError(RuntimeError):
    """The Dask scheduler at the given address could not be reached."""


def check_scheduler_address(address):
    """Refuse a scheduler address that is not ``protocol://host:port`` (ParameterError)."""
    m = re.fullmatch(r"([a-z]+)://(\[[0-9a-fA-F:]+\]|[A-Za-z0-9_.\-]+):(\d{1,5})", str(address))
    if not m or m.group(1) not in SCHEDULER_PROTOCOLS or not 0 < int(m.group(3)) < 65536:
        raise params.ParameterError(
            f"scheduler = {address!r}: expected PROTOCOL://HOST:PORT with PROTOCOL one of "
            f"{', '.join(SCHEDULER_PROTOCOLS)} and PORT 1 .. 65535 (e.g. tcp://10.0.0.5:8786)"
        )
    return address


def connect(address):
    """A client of the scheduler at ``address`` (SchedulerError if none answers)."""
    from dask.distributed import Client

    check_scheduler_address(address)
    try:
        return Client(address, timeout=SCHEDULER_TIMEOUT_S)
    except (OSError, TimeoutError) as exc:
        raise SchedulerError(
            f"no Dask scheduler answered at {address} within {SCHEDULER_TIMEOUT_S:g} s "
            f"({type(exc).__name__}); start one with `dask scheduler` or leave out --scheduler "
            "for a local cluster"
        ) from None


@contextlib.contextmanager
def client(scheduler=None, n_workers=2):
    """A client of the cluster at ``scheduler``, or of a LocalCluster of ``n_workers`` single-threaded
    processes started (and closed) here."""
    from dask.distributed import Client, LocalCluster

    cluster = None
    if scheduler:
        c = connect(scheduler)
    else:
        # no dashboard; the scheduler still serves its health and metrics routes over HTTP, here on a free
        # port of this host (by default it would take 8787, a dashboard's, and warn when two clusters or a
        # user's own dashboard want it)
        cluster = LocalCluster(
            n_workers=n_workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
        )
        c = Client(cluster)
    try:
        yield c
    finally:
        c.close()
        if cluster is not None:
            cluster.close()
