"""What a result store guarantees: one writer at a time, a killed writer seen as such, every chunk
checksummed (a damaged, missing or cut-short chunk is an error naming the array and rows)."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import frbfast.runup as ru
from frbfast.cases import load_case
from frbfast.store import RunStore, StoreError, StoreWarning
from frbfast.store_lock import holder_path, lock_path, writer_alive

CHUNK = 1024  # outputs per chunk: the short run below spans several chunks


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("safety") / "run.zarr"
    return ru.runup(load_case("point_mass"), out=out, t_end=0.04, chunk=CHUNK, progress=False)


def _copy(run, tmp_path):
    dst = tmp_path / "copy.zarr"
    shutil.copytree(run.store, dst)
    return dst


def _holding(store, *, then="sleep"):
    """A child process that takes the store's writer lock, says so on stdout, then sleeps (or creates a
    store whose record says "running" first)."""
    code = f"import sys, time; from frbfast.store_lock import WriterLock; lock = WriterLock({str(store)!r}).acquire(); "
    if then == "running":
        code += (
            "from frbfast.store import RunStore; "
            f"RunStore.create({str(store)!r}, ['a'], ['m'], dict(kind='runup', status='running', "
            "t_reached=0.25, resume=dict(k_out=0, k_step=0)), 8); "
        )
    code += "print('held', flush=True); time.sleep(60)"
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "held"
    return child


def test_a_second_writer_is_refused_by_name_and_the_first_store_is_untouched(run, tmp_path):
    store = _copy(run, tmp_path)
    before = RunStore.open(store).read()
    child = _holding(store)
    try:
        with pytest.raises(StoreError, match=rf"being written by process {child.pid} on host .* since 20"):
            ru.runup(load_case("point_mass", {"C_inner": 2e-5}), out=store, t_end=0.02, progress=False)
        assert writer_alive(store)
    finally:
        child.kill()
        child.wait()
    after = RunStore.open(store).read()
    assert np.array_equal(before[1], after[1]) and RunStore.open(store).meta["status"] == "complete"
    assert not writer_alive(store)  # the operating system released the killed holder's lock


def test_a_writer_killed_mid_run_reads_as_interrupted_with_when(tmp_path):
    store = tmp_path / "run.zarr"
    child = _holding(store, then="running")
    assert RunStore.open(store).meta["status"] == "running"  # its writer is alive
    os.kill(child.pid, signal.SIGKILL)
    child.wait()
    m = RunStore.open(store).meta
    assert m["status"] == "interrupted"
    assert "writer stopped" in m["message"] and m["updated_utc"] in m["message"] and "t = 0.25 s" in m["message"]


def test_a_lock_left_by_a_dead_writer_is_taken_over_with_a_warning(run, tmp_path):
    store = tmp_path / "run.zarr"
    holder_path(store).write_text(json.dumps(dict(host="elsewhere", pid=999999, started_utc="2026-01-01T00:00:00Z")))
    with pytest.warns(StoreWarning, match="took over .*process 999999 on host elsewhere"):
        ru.runup(load_case("point_mass"), out=store, t_end=0.02, progress=False)
    assert lock_path(store).exists() and not holder_path(store).exists()  # released again


def test_sigterm_stops_a_run_as_ctrl_c_does():
    from frbfast import run_writer

    with pytest.raises(KeyboardInterrupt), run_writer.sigterm_as_interrupt():
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL


def _chunk_file(store, name, i):
    arr_dir = store / name / "c" / str(i)
    return arr_dir / "0" if arr_dir.is_dir() else arr_dir


def test_every_chunk_is_checksummed(run, tmp_path):
    store = _copy(run, tmp_path)
    n = RunStore.open(store).recorded()[0]
    assert n > 2 * CHUNK
    for name in ("time", "y", "step_time", "y_step"):
        meta = json.loads((store / name / "zarr.json").read_text())
        assert any(c["name"] == "crc32c" for c in meta["codecs"]), name


@pytest.mark.parametrize("damage", ["flip", "delete", "truncate"])
@pytest.mark.parametrize("name", ["y", "time", "y_step"])
def test_a_damaged_chunk_is_an_error_naming_the_array_and_rows(run, tmp_path, damage, name):
    store = _copy(run, tmp_path)
    i = 1 if _chunk_file(store, name, 1).exists() else 0  # the steps fill fewer chunks than the outputs
    f = _chunk_file(store, name, i)
    data = bytearray(f.read_bytes())
    if damage == "flip":
        for k in range(100, 164):
            data[k] ^= 0xA5
        f.write_bytes(bytes(data))
    elif damage == "delete":
        f.unlink()
    else:
        f.write_bytes(bytes(data[: len(data) // 2]))
    rows = f"{i * CHUNK}-{(i + 1) * CHUNK - 1}"
    with pytest.raises(StoreError, match=rf"array {name!r}.*rows {rows}.*damaged"):
        ru.load(store)
    with pytest.raises(StoreError, match=rf"array {name!r}.*damaged"):
        RunStore.open(store).verify()


def test_garbage_array_metadata_is_a_store_error(run, tmp_path):
    store = _copy(run, tmp_path)
    (store / "y" / "zarr.json").write_text("{not json")
    with pytest.raises(StoreError, match=r"array 'y' cannot be read"):
        ru.load(store)


def test_resume_checks_the_stored_chunks_and_names_a_setting_that_differs(run, tmp_path, monkeypatch):
    from runup_helpers import interrupted_run

    store = tmp_path / "r.zarr"
    case = load_case("point_mass")
    interrupted_run(monkeypatch, case, after=2, out=store, t_end=0.04, chunk=CHUNK)
    with pytest.raises(
        StoreError,
        match=r"holds a different run: dt = 2e-05 \(the store's run: 1e-05\), t_end = 0.05 "
        r"\(the store's run: 0.04\); resume",
    ):
        ru.runup(case, out=store, t_end=0.05, dt=2e-5, chunk=CHUNK, progress=False, resume=True)
    with pytest.raises(StoreError, match=r"C_inner = 2e-05 \(the store's run: 1.5e-05\)"):
        ru.runup(load_case("point_mass", {"C_inner": 2e-5}), out=store, t_end=0.04, chunk=CHUNK, progress=False, resume=True)
    assert RunStore.open(store).recorded()[0] > 0
    _chunk_file(store, "y", 0).unlink()
    with pytest.raises(StoreError, match=r"array 'y' rows 0-1023 are missing"):
        ru.runup(case, out=store, t_end=0.04, chunk=CHUNK, progress=False, resume=True)
