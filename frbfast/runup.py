"""Run-ups: chunked compiled integration of a case into a result store, with progress and resume.

``runup(case)`` integrates the point-mass FRB model (docs/frb-model.md section 5), or a matrix
rotor on one or more FRBs (:mod:`frbfast.models.rotor_frb`), over the case's speed profile with
the compiled Radau IIA integrator, writing the state every ``dt`` seconds (dense output,
independent of the internal steps) and at every accepted step (where the film outputs are
computed: :mod:`frbfast.results`), and appending each chunk to a zarr store on disk
(:mod:`frbfast.store`, from a writer thread while the integrator fills the next chunk). A run whose outputs
fit KEEP_OUTPUTS_BYTES (1 GiB: a 9 s point-mass run-up at dt = 1e-5 s has 65 MB) keeps them in
memory as well, for the result; a longer one cycles two chunk buffers, so the integration's memory
stays constant however long the run, and its result is read from the store. After every chunk the store records
where the run stands; on Ctrl-C or an error it holds everything up to the last chunk and says
where and why it stopped, and ``runup(case, out=store, resume=True)`` continues from there and
ends bit-identical to an uninterrupted run; ``resume=True`` with a later ``t_end`` extends a finished
run to it, bit-identical to a run made to the later end at once.
"""

from __future__ import annotations

import contextlib
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

from . import params
from . import compile_aside, compile_lock, compiling, numba_cache
from . import validity
from .compiling import announced
from .integrate import common
from .integrate import radau
from . import run_stops, run_writer
from .integrate.policy import NEWTON_CHOICES, NEWTON_METHODS, IntegratorPlan, integrator_plan, newton_iteration  # noqa: F401
from .models import contract, registry
from .run_stops import FILMS, RunupError  # noqa: F401  (re-exported: the run's error and its films' names)
from .results import STAT_NAMES, STATE_NAMES, RunupResult, load, load_table
from .results import make_result  # noqa: F401  (re-exported)
from .run_settings import VERIFY_FACTOR, check_options, settings_of
from .run_start import check_room, labelled, open_store, store_path

__all__ = ["runup", "load", "RunupResult", "RunupError", "STATE_NAMES", "STAT_NAMES"]
DEFAULT_CHUNK = 65536  # outputs per chunk (point mass: 4.7 MB, 0.66 s simulated at dt = 1e-5 s)
KEEP_OUTPUTS_BYTES = 2**30  # runs whose outputs fit keep them in memory as they are stored (see runup)
DEFAULT_H_JUMP = 1e-6  # s: see runup(h_jump=...)


@announced
def runup(
    case,
    film=None,
    out=None,
    dt=None,
    t_end=None,
    progress=True,
    resume=False,
    chunk=DEFAULT_CHUNK,
    h_max=None,
    h_min=1e-14,
    h_jump=DEFAULT_H_JUMP,
    newton="auto",
    accept_inaccurate_table=False,
    verify=False,
    newton_tol=None,
    outside_validity="stop",
    rtol=None,
    atol=None,
):
    """Integrate a run-up of ``case`` and return its :class:`RunupResult`.

    Parameters
    ----------
    case : PointMassCase, RotorCase or BeamCaseSpec (a finite-element case, built with its defaults)
    film : {"table", "exact", "rectangle"}, optional   film method (default: the case's)
    out : path, optional      result store directory (default: a new temporary directory)
    dt : float, optional      output interval (s), default the case's output_dt
    rtol, atol : float, optional   the integrator's tolerances (atol in m), default the case's (the case keys
                              rtol and atol: a run setting can be given either way)
    t_end : float, optional   simulated time (s), default the case's duration
    progress : bool           progress bar with the current shaft speed
    resume : bool             continue the run stored at ``out``; with a later ``t_end`` than its own, extend
                              it (complete or interrupted) to that end, bit-identical to a run made to it at once
    chunk : int               outputs per chunk written to disk (each chunk restarts the integrator's
                              Newton state with a fresh Jacobian, so a different chunk size changes the
                              result within the tolerance; the same inputs give bit-identical results)
    h_max : float, optional   largest internal step (s)
    h_min : float             smallest internal step (s); below it the run stops (step size underflow)
    h_jump : float            literal-thesis mode (cavitation margin 0) only: a step of at most h_jump (s)
                              in which a film's squeeze-wedge velocity reverses (its shear jumps) is
                              accepted and the controller restarts after it, instead of creeping; the
                              local error this admits is O(h_jump * jump of the ring's acceleration)
    newton : {"auto", "simplified", "full"}   the integrator's Newton iteration: one Jacobian per
                              step for all stages ("simplified"), or a Jacobian at every stage and
                              iteration with the coupled stage system ("full": its cost grows as the
                              cube of the state count). "auto" (default) takes "full" for the point
                              mass with table films and the cavitation margin, "simplified"
                              elsewhere (:func:`newton_iteration`).
                              Measured on the point mass: see benchmarks/RESULTS.md and
                              :mod:`frbfast.integrate.radau`.
    accept_inaccurate_table : bool   run with a film table that fails its load-time accuracy
                              check (:func:`frbfast.film.tables.load`); recorded in the store
    newton_tol : float, optional   stopping tolerance of the Newton iteration (scaled norm);
                              default :func:`frbfast.integrate.radau.newton_tolerance`
    outside_validity : {"stop", "warn"}   where the run leaves the film model's validity (a film within
                              1 % of contact for longer than 0.01 s, a peak pressure above 200 MPa:
                              :mod:`frbfast.validity`): stop with a RunupError naming it (default), or go
                              on and carry it into the record, the summary and a warning
    verify : bool             then run the same case again at a tenth of rtol and atol (store
                              ``<out stem>_verify.zarr`` beside ``out``), attached as
                              ``result.verification``; the analysis reports how far every
                              headline number moves between the two (its numerical uncertainty)

    Returns
    -------
    RunupResult    outputs every dt, the accepted step points (film outputs are computed there),
                   the store's record (:mod:`frbfast.results`)

    Raises
    ------
    RunupError    the integration stopped early (partial results stay in the store)
    KeyboardInterrupt   after marking the store "interrupted" (resume with resume=True)
    """
    if rtol is not None or atol is not None:
        given = {k: v for k, v in (("rtol", rtol), ("atol", atol)) if v is not None}
        case = registry.built_case(case).with_options(**given)
    model = registry.model_for(case)
    case = model.case
    s = settings_of(model, film, dt, t_end, chunk, h_max, h_min, h_jump, newton, newton_tol)
    model = registry.model_for(case, s.film)  # the compiled functions of the run's film method
    check_options(case, s, resume, out, accept_inaccurate_table, verify, outside_validity)
    p = model.pack_params(s.film)
    out = store_path(out, case)  # the first side effect: every input is checked by now
    check_room(out, s.t_end, s.dt, len(model.state_names))
    with run_writer.one_writer(out), run_writer.sigterm_as_interrupt():  # one writer; kill -TERM as Ctrl-C
        with _compile_aside(model) as aside, compiling.collecting():  # a first run compiles on both cores
            with compiling.stage("the film kernels and the table's accuracy check"):  # one line, on a first run only
                tab = load_table(case, s.film, accept_inaccurate_table)
            store, start = open_store(out, model, p, s, resume)
            result = _integrate(model, p, tab, store, start, s, progress, outside_validity, aside)
    if verify:
        tight = case.with_options(rtol=case.run.rtol / VERIFY_FACTOR, atol=case.run.atol / VERIFY_FACTOR)
        vpath = Path(out).parent / f"{Path(out).stem}_verify.zarr"
        result.verification = runup(
            tight,
            film=s.film,
            out=vpath,
            dt=s.dt,
            t_end=s.t_end,
            progress=progress,
            chunk=s.chunk,
            h_max=s.h_max,
            h_min=s.h_min,
            h_jump=s.h_jump,
            newton=newton,
            accept_inaccurate_table=accept_inaccurate_table,
            outside_validity=outside_validity,
        )
    return result


def _integrate(model, p, tab, store, start, s, progress, outside_validity, aside):
    """Integrate chunk after chunk into the store (the writer thread stores each while the next is
    integrated) and mark the store complete, failed or interrupted; the run's :class:`RunupResult`.
    ``aside``: what a first run compiles in a child process (:func:`_compile_aside`)."""
    case, layout = model.case, model.layout
    state, y, k_out, k_step, stats = start
    plan = s.plan
    n_margin = model.n_margin(p)
    n_pairs = n_margin if plan.literal_thesis else 0  # one direction pair per film
    work = np.empty(model.n_work)
    buffers = run_writer.OutputBuffers(
        store,
        s.chunk,
        s.t_end,
        s.dt,
        len(model.state_names),
        start,
        resume=k_out > 0 or k_step > 0,
        keep_bytes=KEEP_OUTPUTS_BYTES,
    )
    n_step_out = np.zeros(1, dtype=np.int64)
    flags, opts = radau.settings(
        s.rtol,
        s.dt,
        h_min=s.h_min,
        h_max=s.h_max,
        h_jump=s.h_jump,
        newton_tol=s.newton_tol,
        use_jac=plan.use_jac,
        newton=plan.newton_code,
        n_kin=plan.n_kinematic,
        n_margin=n_margin,
        n_pairs=n_pairs,
        n_slow=plan.n_slow,
    )
    _compile(model, p, tab, y, aside)
    guard = _guard(model, p, tab, case)
    if k_step > 0:  # a resumed run: what its stored steps found, and the near-contact time they carry
        guard.check(*store.read_steps())
    writer = run_writer.ChunkWriter(store, guard)
    bar = _progress(progress, s.t_end, case.name, state[0])
    wall0 = time.perf_counter()
    pace = run_stops.Pace(wall0, float(state[0]), int(stats[run_stops.S_ACCEPTED]))
    rpm_at = lambda t: run_stops.rpm_at(model, p, t)
    chunk_start = store.meta.get("extend_from")
    try:
        i_buf = 0
        while state[0] < s.t_end:
            chunk_start = dict(
                resume=dict(state=state.copy(), y=y.copy(), k_out=k_out, k_step=k_step), stats=labelled(stats)
            )  # where an extension to a later t_end starts
            writer.wait_for(i_buf)  # the chunk before last is stored (or its error raised here)
            buf_t, buf_y = buffers.outputs(i_buf, k_out)
            sbuf_t, sbuf_y = buffers.step_bufs[i_buf]
            stats[common.S_STATUS] = common.ST_DONE
            nw = radau.radau_chunk(
                model.rhs,
                model.jac,
                model.monitor,
                flags,
                opts,
                state,
                y,
                s.t_end,
                p,
                tab,
                work,
                model.state_atol,
                k_out,
                buf_y,
                buf_t,
                sbuf_y,
                sbuf_t,
                n_step_out,
                stats,
            )
            ns = int(n_step_out[0])
            k_out += nw
            k_step += ns
            buffers.kept_steps(sbuf_t[:ns], sbuf_y[:ns])
            writer.submit(
                i_buf,
                buf_t[:nw],
                buf_y[:nw],
                sbuf_t[:ns],
                sbuf_y[:ns],
                dict(
                    t_reached=float(state[0]),
                    resume=dict(state=state.copy(), y=y.copy(), k_out=k_out, k_step=k_step),
                    stats=labelled(stats),
                ),
            )
            i_buf = 1 - i_buf
            if bar is not None:
                bar.update(float(state[0]) - bar.n)
                bar.set_postfix_str(f"{rpm_at(state[0]):,.0f} RPM")
            st = int(stats[common.S_STATUS])
            if st not in (common.ST_DONE, common.ST_BUFFER_FULL):
                writer.close()
                raise run_stops.failure(st, state, y, p, case, store, stats, model, layout)
            if outside_validity == "stop" and guard.first() is not None:
                writer.close()
                raise run_stops.outside(guard.first(), state, case, store, model, p)
            pace.check(state, stats, s.t_end, case, layout, y, rpm_at)
        writer.close()
    except KeyboardInterrupt:
        writer.close(raise_errors=False)
        t_w = float(store.meta["t_reached"])
        store.update(
            status="interrupted",
            message=f"interrupted at t = {t_w:.6g} s ({rpm_at(t_w):,.0f} RPM); "
            "resume with runup(case, out=..., resume=True) or frbfast runup --resume",
        )
        raise
    except RunupError as exc:
        store.update(status="failed", message=str(exc))
        raise
    except Exception as exc:  # e.g. a write failed (disk full): say so if the store still can
        writer.close(raise_errors=False)
        try:
            store.update(status="failed", message=f"{type(exc).__name__}: {exc}")
        except Exception:  # noqa: BLE001 - the original error is the one to report
            pass
        raise
    finally:
        writer.close(raise_errors=False)
        if bar is not None:
            bar.close()
    if outside_validity == "stop" and guard.first() is not None:  # found in the last chunk
        exc = run_stops.outside(guard.first(), state, case, store, model, p)
        store.update(status="failed", message=str(exc))
        raise exc
    store.update(
        status="complete",
        message="",
        outside_validity=guard.findings,
        extend_from=chunk_start,
        wall_time_s=store.meta.get("wall_time_s", 0.0) + time.perf_counter() - wall0,
    )
    for f in guard.findings:
        warnings.warn(f"outside the model's validity: {f['message']}", params.AccuracyWarning, stacklevel=4)
    return buffers.result(store, case, k_out, p, tab)


def _guard(model, p, tab, case):
    """The run's :class:`frbfast.validity.Guard` (each FRB's inner and outer film, named as in messages)."""
    frbs = case.frbs

    def name(k, j):
        return (f"FRB {k + 1} " if len(frbs) > 1 else "") + run_stops.FILMS[j]

    return validity.Guard(model, p, tab, len(frbs), name, lambda t: run_stops.rpm_at(model, p, t))


INTEGRATOR, JACOBIAN = "integrator", "jacobian"  # what a first run's child compiles (frbfast.compile_aside)


@contextlib.contextmanager
def _compile_aside(model):
    """A first run's compiling on the other core (:mod:`frbfast.compile_aside`). Where the integrator is
    neither compiled nor in numba's cache, its child starts at once (where the cache cannot tell, as soon
    as numba first compiles anything inside this block: the film table's load-time check is a first
    run's first compilation); where the integrator is there but the model's Jacobian is not, the
    Jacobian's child starts at once. Yields a list that then holds (INTEGRATOR or JACOBIAN, the child or
    None where none could be started), else stays empty."""
    aside = []
    kernel = radau.radau_chunk_kernel
    integrator = True if kernel.signatures else numba_cache.in_cache(kernel, radau.CHUNK_SIG)
    if integrator is False:
        aside.append((INTEGRATOR, radau.compile_chunk_aside()))
    if integrator is None:
        with compiling.when_compiling(lambda: aside.append((INTEGRATOR, radau.compile_chunk_aside()))):
            yield aside
        return
    if integrator and numba_cache.in_cache(model.jac, radau.model_signature(radau.JAC_SIG)) is False:
        aside.append((JACOBIAN, jacobian_aside(model.name, contract.method_code(model.case))))
    yield aside


def jacobian_aside(model_name, method):
    """Start compiling the Jacobian of model ``model_name`` (one of
    :data:`frbfast.models.registry.MODELS`) for the film method code ``method`` into numba's cache in a
    child process (:func:`compile_jacobian`); the child, or None (:func:`frbfast.compile_aside.child`)."""
    return compile_aside.child(f"from frbfast import runup; runup.compile_jacobian({model_name!r}, {int(method)})")


def compile_jacobian(model_name, method):
    """Compile (or load from numba's cache) the Jacobian ``jac_packed`` of a model's film method to the
    integrator's signature: what :func:`jacobian_aside`'s child runs."""
    jac = registry.model_module(model_name).compiled(method)[1]
    with compile_lock.compiling_alone(jac, f"{model_name}-jacobian-{int(method)}"):  # one child compiles, the rest load
        radau.compile_model_functions(None, jac, None)


def _compile(model, p, tab, y, aside):
    """Compile (or load from numba's cache) the model's functions, its film outputs along a trajectory
    (what the validity checks and the analysis call) and the integrator. Where a child compiles the
    integrator or the model's Jacobian (``aside``, :func:`_compile_aside`), the rest compiles meanwhile
    here, and what the child compiled is then loaded from the cache it filled (or compiled here, where
    the child failed)."""
    kind, child = aside[0] if aside else (None, None)
    with compiling.stage(_stage_label(model, kind)):  # said on a first run only
        with compile_lock.compiling_alone(model.rhs, f"{model.name}-{contract.method_code(model.case)}"):
            jac_aside = kind == JACOBIAN and child is not None
            radau.compile_model_functions(model.rhs, None if jac_aside else model.jac, model.monitor)
            model.film_outputs_along(np.zeros(1), np.ascontiguousarray(y[None, :]), p, tab, 0)  # its compile
            if jac_aside:
                child.wait()
                radau.compile_model_functions(None, model.jac, None)
        if kind == INTEGRATOR and child is not None:
            child.wait()
        radau.compiled_chunk()  # loaded from the cache the child filled, or compiled here


def _stage_label(model, kind):
    """What a first run says it compiles: the model, and the integrator where that is not compiled yet."""
    label = compiling.label_of(registry.MODELS[model.name])
    kernel = radau.radau_chunk_kernel
    if kind == INTEGRATOR or not (kernel.signatures or numba_cache.in_cache(kernel, radau.CHUNK_SIG)):
        label += " and the integrator"
    return label


def compile_for(case, film=None, dt=None):
    """Compile (or load from numba's cache) every kernel a run of ``case`` needs, by a short run-up of it
    (0.01 s, or three output intervals ``dt``) into a temporary directory that is removed again."""
    dt = dt if dt is not None else case.run.output_dt
    with tempfile.TemporaryDirectory(prefix="frbfast-compile-") as d:
        runup(case, film=film, out=Path(d) / "run.zarr", dt=dt, t_end=max(0.01, 3.0 * dt), progress=False)


def _progress(progress, total, name, start):
    if not progress:
        return None
    from tqdm import tqdm

    bar = tqdm(
        total=total,
        unit="s",
        desc=f"run-up {name}",
        initial=start,
        bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.3f}/{total:.3f} s [{elapsed}<{remaining}{postfix}]",
    )
    return bar
