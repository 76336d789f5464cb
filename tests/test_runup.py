"""The run-up: store, resume, determinism, failures, and the model against exact films."""

import math

import numpy as np
import pytest

import frbfast.runup as ru
from frbfast import equilibrium
from frbfast.cases import load_case
from frbfast.models import registry
from frbfast.store import RunStore, StoreError
from runup_helpers import assert_jacobian_is_forward_differences, central_differences, interrupted_run, point_mass_state


@pytest.fixture(scope="module")
def point_mass():
    return load_case("point_mass")


def test_store_holds_the_run_and_derived_outputs(point_mass, tmp_path):
    r = ru.runup(point_mass, t_end=0.2, out=tmp_path / "a", progress=False, chunk=5000)
    assert r.status == "complete" and len(r.t) == 20001  # 0 .. 0.2 s inclusive
    assert np.allclose(r.t, np.arange(20001) * 1e-5, atol=1e-15)
    assert np.allclose(r.shaft_speed, 2618.0 * r.t, rtol=1e-3)  # 25,000 RPM/s
    assert np.nanmax(r.ring_speed_ratio) < 0.5 and np.all(r.eps_s_star < 1)
    back = ru.load(tmp_path / "a")
    assert np.array_equal(back.y, r.y) and back.meta["formulation"]["wedge"] == "thesis"
    # every step evaluates the model: fused right-hand-side-and-Jacobian calls (full Newton takes
    # the end-of-step right-hand side from them, so few plain ones remain) or plain calls
    assert r.stats["accepted"] > 0
    assert r.stats["rhs_evaluations"] + r.stats["jacobians"] >= 3 * r.stats["steps"]


def test_identical_input_gives_identical_output(point_mass, tmp_path):
    a = ru.runup(point_mass, t_end=0.1, out=tmp_path / "a", progress=False)
    b = ru.runup(point_mass, t_end=0.1, out=tmp_path / "b", progress=False)
    assert np.array_equal(a.y, b.y)


def test_interrupted_run_resumes_to_the_same_end(point_mass, tmp_path, monkeypatch):
    full = ru.runup(point_mass, t_end=0.15, out=tmp_path / "full", progress=False, chunk=3000)
    interrupted_run(monkeypatch, point_mass, t_end=0.15, out=tmp_path / "cut", chunk=3000)
    partial = ru.load(tmp_path / "cut")
    assert partial.status == "interrupted" and "resume" in partial.meta["message"]
    # the chunk in flight may be on disk beyond the recorded resume point; resume truncates it
    assert 0 < partial.meta["resume"]["k_out"] <= len(partial.t) < len(full.t)
    assert np.array_equal(partial.y, full.y[: len(partial.t)])
    resumed = ru.runup(point_mass, t_end=0.15, out=tmp_path / "cut", progress=False, chunk=3000, resume=True)
    assert np.array_equal(resumed.y, full.y) and np.array_equal(resumed.t, full.t)


def test_a_failed_write_stops_all_later_writes(point_mass, tmp_path, monkeypatch):
    """Chunks are stored by a writer thread while the integrator goes on: when one write fails,
    no later chunk is stored, the error reaches the caller, and the store holds the chunks
    before it with a resume point that matches them."""
    full = ru.runup(point_mass, t_end=0.1, out=tmp_path / "full", progress=False, chunk=2000)
    calls = {"n": 0}
    real = RunStore.append

    lengths = []

    def disk_full_on_the_third(self, t, y):
        calls["n"] += 1
        if calls["n"] == 3:
            raise OSError("No space left on device")
        real(self, t, y)
        lengths.append(len(t))

    monkeypatch.setattr(RunStore, "append", disk_full_on_the_third)
    with pytest.raises(OSError, match="No space left"):
        ru.runup(point_mass, t_end=0.1, out=tmp_path / "cut", progress=False, chunk=2000)
    monkeypatch.setattr(RunStore, "append", real)
    assert calls["n"] == 3  # nothing was written after the failure
    partial = ru.load(tmp_path / "cut")
    assert partial.status == "failed" and "No space left" in partial.meta["message"]
    n = partial.meta["resume"]["k_out"]
    assert len(partial.t) == n == sum(lengths) and len(lengths) == 2 and n < len(full.t)
    assert np.array_equal(partial.y, full.y[:n])
    resumed = ru.runup(point_mass, t_end=0.1, out=tmp_path / "cut", progress=False, chunk=2000, resume=True)
    assert np.array_equal(resumed.y, full.y)


def test_failure_stops_with_a_specific_error(point_mass, tmp_path):
    """A step size below h_min stops the run with an error naming time, speed, film and eps."""
    case = point_mass
    with pytest.raises(ru.RunupError) as exc:
        ru.runup(case, t_end=0.05, out=tmp_path / "c", progress=False, h_min=1e-3)
    msg = str(exc.value)
    assert "stopped at t =" in msg and "RPM" in msg and "step size underflow" in msg
    assert "eps_inner =" in msg and "eps_outer =" in msg
    assert exc.value.store == str(tmp_path / "c")
    partial = ru.load(tmp_path / "c", case)
    assert partial.status == "failed" and partial.meta["message"] == msg


def test_table_and_exact_films_give_the_same_trajectory(point_mass, tmp_path):
    a = ru.runup(point_mass, film="table", t_end=0.05, out=tmp_path / "t", progress=False)
    b = ru.runup(point_mass, film="exact", t_end=0.05, out=tmp_path / "e", progress=False)
    scale = np.abs(b.y[:, :4]).max()
    assert np.abs(a.y[:, :4] - b.y[:, :4]).max() < 1e-3 * scale
    assert np.allclose(a.ring_speed[1:], b.ring_speed[1:], rtol=1e-3)


def test_verification_case_settles_to_the_equilibrium(tmp_path):
    case = load_case("verification", {"film": "exact"})
    eq = equilibrium.solve(case, 120.0)
    r = ru.runup(case, t_end=12.0, dt=1e-2, out=tmp_path / "v", progress=False)
    y = r.y[-1]
    assert np.max(np.abs(y[:4] - eq.state()[:4])) < 1e-4 * 36e-6
    assert math.isclose(y[8], eq.state()[8], rel_tol=1e-4)


def test_bad_runup_input(point_mass):
    from frbfast.params import ParameterError

    with pytest.raises(ParameterError, match="dt = -1"):
        ru.runup(point_mass, dt=-1.0, progress=False)
    with pytest.raises(ParameterError, match="film = 'fast'"):
        ru.runup(point_mass, film="fast", progress=False)
    with pytest.raises(ParameterError, match="needs a point-mass or rotor case, got SensitivityStudy"):
        ru.runup(load_case("sensitivity"), progress=False)
    with pytest.raises(ParameterError, match="newton = 'exact': allowed values are 'auto', 'simplified', 'full'"):
        ru.runup(point_mass, newton="exact", progress=False)


def test_full_newton_follows_the_same_run_up(point_mass):
    """newton="full" (a Jacobian per stage and iteration) integrates the same ODE: to 37,500 RPM,
    through the onset of whirl, its ring speed ratio stays within 0.01 (3 % of the ratio) of the
    simplified iteration's, in fewer steps (its steps are set by the error estimate). "auto" is
    full Newton here (point mass, tables, margin) and the simplified iteration with the exact
    film, the literal-thesis mode and the finite-element rotors."""
    from frbfast.cases import load_case

    point_mass_model = registry.model_for(point_mass)
    rotor_frb = registry.model_for(load_case("demonstrator"))
    a = ru.runup(point_mass, t_end=1.5, progress=False, newton="simplified")
    b = ru.runup(point_mass, t_end=1.5, progress=False, newton="full")
    m = a.shaft_speed_rpm > 2000.0
    assert np.nanmax(np.abs(a.ring_speed_ratio[m] - b.ring_speed_ratio[m])) < 0.01
    assert b.stats["accepted"] < 0.6 * a.stats["accepted"]
    assert a.meta["settings"]["newton"] == "simplified" and b.meta["settings"]["newton"] == "full"
    c = ru.runup(point_mass, t_end=0.05, progress=False)
    assert c.meta["settings"]["newton"] == "full"
    assert ru.newton_iteration(point_mass_model, "exact", "auto") == "simplified"
    assert ru.newton_iteration(point_mass_model, "table", "auto", literal=True) == "simplified"
    assert ru.newton_iteration(rotor_frb, "table", "auto") == "simplified"


def test_table_and_exact_films_give_the_same_ring_speed_ratio_curve(point_mass, tmp_path):
    """Over a longer span (0 to 25,000 RPM) the ring speed ratio curves agree within what rtol 1e-3
    allows on a ratio of ~0.3 (measured: 4e-5), both integrated the same way (the simplified
    iteration: newton="auto" would take full Newton with the table only)."""
    a = ru.runup(point_mass, film="table", t_end=1.0, dt=1e-3, out=tmp_path / "t", progress=False, newton="simplified")
    b = ru.runup(point_mass, film="exact", t_end=1.0, dt=1e-3, out=tmp_path / "e", progress=False, newton="simplified")
    sl = slice(50, None)  # from 1,250 RPM on (the ratio is 0/0 at rest)
    diff = np.abs(a.ring_speed_ratio[sl] - b.ring_speed_ratio[sl])
    assert diff.max() < 3e-4


def test_point_mass_jacobian_matches_central_differences_of_the_rhs(point_mass, tmp_path):
    """jac_packed (analytic film derivatives, exact kinematic rows and chain rule) against central
    differences of the whole right-hand side, on states along a run-up; the right-hand side it
    writes as well (the fused evaluation) against rhs_packed."""
    from frbfast.models import point_mass as point_mass_model

    r = ru.runup(point_mass, t_end=0.3, dt=1e-3, out=tmp_path / "j", progress=False)
    p = point_mass_model.pack_params(point_mass)
    tab = ru.load_table(point_mass, "table")
    work = np.empty(point_mass_model.N_WORK)
    model = registry.model_for(point_mass)  # the compiled functions of its film method
    for k in (50, 150, 299):
        t, y = float(r.t[k]), np.ascontiguousarray(r.y[k])
        f0 = np.empty(9)
        model.rhs(t, y, p, tab, work, f0)
        steps = 1.49e-8 * np.maximum(np.abs(y), 1e-10 + 1e-3 * np.abs(y))
        J = np.empty((9, 9))
        f_fused = np.full(9, np.nan)
        model.jac(t, y, f_fused, steps, p, tab, work, J)
        # the fused evaluation's right-hand side (point_mass_model.JAC_WRITES_RHS) is rhs_packed's to rounding
        assert np.allclose(f_fused, f0, rtol=1e-12, atol=1e-12 * np.abs(f0).max())
        Jc = central_differences(model.rhs, t, y, p, tab, work, lambda j: 1e-5 * max(abs(y[j]), 1e-9))
        for i in range(4, 9):  # each row to 1e-4 of its largest entry
            assert np.abs(J[i] - Jc[i]).max() < 1e-4 * np.abs(Jc[i]).max(), (k, i)
        assert np.array_equal(J[:4], np.hstack([np.zeros((4, 4)), np.eye(4), np.zeros((4, 1))]))


def test_point_mass_jacobian_where_the_table_does_not_serve_both_films(point_mass):
    """jac_packed's two other paths. A film in a cell that the table's validity map sends to the exact
    solver: dy/dt the right-hand side's own, bit for bit, and the load rows the film-by-film Jacobian's
    (:func:`frbfast.models.frb.frb_load_jacobian`, the table's derivatives by another chain of calls) to
    rounding. A centred film (eps < 1e-6, where the table's derivatives do not apply): the forward
    differences of the right-hand side with the integrator's suggested steps, bit for bit."""
    from frbfast.film import dispatch
    from frbfast.film.table_kernel import N_META
    from frbfast.models import frb
    from frbfast.models import point_mass as pmm

    model = registry.model_for(point_mass)
    p = pmm.pack_params(point_mass)
    tab = ru.load_table(point_mass, "table")
    tmeta, tdata = tab[:N_META], tab[N_META:]
    fi, fo = p[pmm.P_FI : pmm.P_FO], p[pmm.P_FO : pmm.P_NK]
    work = np.empty(pmm.N_WORK)
    t = 0.5
    ws = pmm.shaft_speed(pmm.speed_profile(p), t)[0]
    rng = np.random.default_rng(7)

    def bearing_state(y):
        return frb.BearingState(*(float(v) for v in (y[0], y[1], y[4], y[5], ws, y[2], y[3], y[6], y[7], y[8])))

    def film_codes(y):
        out, d = np.empty(6), np.empty((6, 6))
        st = bearing_state(y)
        return tuple(
            dispatch.calls_for(dispatch.METHOD_TABLE).jacobian(fp, tmeta, tdata, motion(st), out, d)
            for fp, motion in ((fi, frb.inner_motion), (fo, frb.outer_motion))
        )

    def jacobian(y, steps):
        f0, f_fused, J = np.empty(9), np.full(9, np.nan), np.empty((9, 9))
        model.rhs(t, y, p, tab, work, f0)
        model.jac(t, y, f_fused, steps, p, tab, work, J)
        assert np.array_equal(f_fused, f0)
        assert np.array_equal(J[:4], np.hstack([np.zeros((4, 4)), np.eye(4), np.zeros((4, 1))]))
        return J

    states = (point_mass_state(rng, p, ws, *rng.uniform(0.1, 0.9, 2)) for _ in range(500))
    flagged = next(y for y in states if sorted(film_codes(y)) == [dispatch.JAC_TABLE, dispatch.JAC_TABLE_SPLINE_VALUES])
    steps = 1.49e-8 * np.maximum(np.abs(flagged), 1e-10)
    J = jacobian(flagged, steps)
    dL, ld = np.empty((frb.N_LOADS, frb.N_INPUTS)), np.empty(frb.N_LOADS)
    frb.calls_for(dispatch.METHOD_TABLE).load_jacobian(
        fi, fo, tmeta, tdata, bool(p[pmm.M_DRAG] != 0.0), bearing_state(flagged), steps[list(pmm.FRB_INPUT_STATE)], dL, ld, False
    )
    masses = p[pmm.M_MS], p[pmm.M_MS], p[pmm.M_MR], p[pmm.M_MR], p[pmm.M_IR]
    for r, m in enumerate(masses):
        row = np.zeros(9)
        row[list(pmm.FRB_INPUT_STATE)] = dL[r] / m
        assert np.allclose(J[4 + r], row, rtol=1e-9, atol=1e-12 * np.abs(row).max()), r

    centred = point_mass_state(rng, p, ws, 0.4, 5e-7)  # below the table's eps of 1e-6
    assert dispatch.JAC_NONE in film_codes(centred)
    assert_jacobian_is_forward_differences(model, t, centred, p, tab, 1.49e-8 * np.maximum(np.abs(centred), 1e-10))


def test_outputs_kept_in_memory_equal_the_stored_ones(point_mass, tmp_path, monkeypatch):
    """A run whose outputs fit KEEP_OUTPUTS_BYTES returns the arrays it filled; a longer one reads
    its result back from the store. Both give the same result, bit for bit, and the same store."""
    kept = ru.runup(point_mass, t_end=0.05, out=tmp_path / "kept", progress=False, chunk=1500)
    monkeypatch.setattr(ru, "KEEP_OUTPUTS_BYTES", 0)
    read = ru.runup(point_mass, t_end=0.05, out=tmp_path / "read", progress=False, chunk=1500)
    assert len(kept.t) == 5001 and np.array_equal(kept.t, read.t) and np.array_equal(kept.y, read.y)
    back = ru.load(tmp_path / "kept")
    assert np.array_equal(back.t, kept.t) and np.array_equal(back.y, kept.y)
    assert np.array_equal(kept._speeds(kept.t_step), back._film_outputs()[1])  # the profile's w_s at the steps


def test_every_compiled_function_states_its_fastmath_flags():
    # numba lets a function without explicit flags inherit them from the caller that compiles it
    # first: results would then depend on the order of compilation. The package compiles without
    # fastmath: with FMA contraction on the hot kernels (0.85x for the table kernel) the film
    # Jacobians differed by up to 2.5e-13 between a run that compiled them and one that loaded
    # them from numba's cache, so results were not reproducible from one process to the next
    import importlib
    import pkgutil

    import frbfast
    from numba.core.registry import CPUDispatcher

    missing = []
    for info in pkgutil.walk_packages(frbfast.__path__, "frbfast."):
        if info.name.endswith(".__main__"):  # a program (python -m frbfast.cli), not a module to import
            continue
        mod = importlib.import_module(info.name)
        for name, obj in vars(mod).items():
            if isinstance(obj, CPUDispatcher) and obj.py_func.__module__ == mod.__name__:
                if "fastmath" not in obj.targetoptions:
                    missing.append(f"{mod.__name__}.{name}")
    assert not missing, missing


def test_the_tolerances_can_be_given_as_the_case_keys_or_to_runup(point_mass, tmp_path):
    """Every run setting the two ways: runup(case, rtol=...) is the run of the case with that rtol, bit for
    bit, and records it; --rtol outside its range is refused by name."""
    from frbfast.cli import main

    a = ru.runup(point_mass, t_end=0.05, rtol=1e-4, atol=1e-11, out=tmp_path / "a.zarr", progress=False)
    b = ru.runup(point_mass.with_options(rtol=1e-4, atol=1e-11), t_end=0.05, out=tmp_path / "b.zarr", progress=False)
    assert np.array_equal(a.y, b.y) and a.meta["settings"]["rtol"] == 1e-4 and a.meta["settings"]["atol"] == 1e-11
    assert main(["runup", "point_mass", "--rtol", "0.5", "--t-end", "0.05", "--out", str(tmp_path / "c")]) == 2


@pytest.mark.parametrize("keep", [True, False], ids=["kept in memory", "read from the store"])
def test_resume_extends_a_finished_run_bit_identical_to_one_run_at_once(point_mass, tmp_path, monkeypatch, keep):
    """runup(..., t_end=T2, resume=True) on a store complete to T1 < T2 gives the run made to T2 at once:
    every output, step point and counter bit for bit (the old run's last chunk, whose last step was cut to
    T1, is integrated again)."""
    if not keep:
        monkeypatch.setattr(ru, "KEEP_OUTPUTS_BYTES", 0)
    at_once = ru.runup(point_mass, t_end=0.012, out=tmp_path / "once", progress=False, chunk=300)
    first = ru.runup(point_mass, t_end=0.0075, out=tmp_path / "ext", progress=False, chunk=300)
    assert first.status == "complete" and len(first.t) < len(at_once.t)
    ext = ru.runup(point_mass, t_end=0.012, out=tmp_path / "ext", progress=False, chunk=300, resume=True)
    back = ru.load(tmp_path / "ext")
    for r in (ext, back):
        assert r.status == "complete"
        assert np.array_equal(r.t, at_once.t) and np.array_equal(r.y, at_once.y)
        assert np.array_equal(r.t_step, at_once.t_step) and np.array_equal(r.y_step, at_once.y_step)
        assert r.stats == at_once.stats
    assert back.meta["settings"] == at_once.meta["settings"]
    # and again from the extended store, through an interrupted one
    from runup_helpers import interrupted_run

    interrupted_run(monkeypatch, point_mass, after=2, out=tmp_path / "cut", t_end=0.0075, chunk=300)
    cut = ru.runup(point_mass, t_end=0.012, out=tmp_path / "cut", progress=False, chunk=300, resume=True)
    assert np.array_equal(cut.y, at_once.y) and np.array_equal(cut.y_step, at_once.y_step)


def test_resume_to_an_earlier_end_or_with_another_setting_is_refused_by_name(point_mass, tmp_path):
    ru.runup(point_mass, t_end=0.006, out=tmp_path / "a", progress=False, chunk=300)
    with pytest.raises(
        StoreError,
        match=r"t_end = 0.004 s: store .* holds a run to t_end = 0.006 s; resume "
        r"extends a run to a later t_end only",
    ):
        ru.runup(point_mass, t_end=0.004, out=tmp_path / "a", progress=False, chunk=300, resume=True)
    with pytest.raises(
        StoreError,
        match=r"different run: t_end = 0.008 \(the store's run: 0.006\), chunk = 200 "
        r"\(the store's run: 300\); resume",
    ):
        ru.runup(point_mass, t_end=0.008, out=tmp_path / "a", progress=False, chunk=200, resume=True)
    assert ru.load(tmp_path / "a").status == "complete"  # a refused extension leaves the store as it was
