"""Thermal run-ups: the films' and the ring's temperatures as states (frbfast.models.point_mass_thermal,
docs/frb-model.md section 11), against the steady thermal solve, the isothermal limit and the run-up's
contracts (determinism, resume, store, failures)."""

import re

import numpy as np
import pytest

import frbfast.runup as ru
from frbfast.models import registry
from frbfast import params, thermal
from frbfast.cases import load_case
from runup_helpers import assert_jacobian_is_forward_differences, central_differences, interrupted_run, point_mass_state
from runup_helpers import two_mass_rotor_case

OIL = ["oil=5W-30", "oil_supply_temperature_c=90"]


@pytest.fixture(scope="module")
def hot():
    """The point mass with 5W-30 at 90 C, a short run-up to 60,000 RPM."""
    return load_case("point_mass", OIL + ["shaft_speed_rpm=[0, 60000]", "output_dt=1e-4"])


@pytest.mark.parametrize("extra", [[], ["thermal_growth=true"], ["film_model=finite"]])
def test_a_settled_run_is_the_steady_thermal_state(tmp_path, extra):
    """Two methods, one balance: a run at constant speed of a shaft heavy enough for a stable static
    operating point (20 kg, no unbalance) settles to what thermal.steady_state solves (hybrid Powell on
    the algebraic balance) at that speed; the ring is made fast (tau = m_r c_r / (h A) = 0.13 s) so that
    1.5 s settle it to 1e-5 K. With short films, with thermal growth of the clearances, with finite films."""
    case = load_case(
        "point_mass",
        OIL
        + [
            "shaft_speed_rpm=100000",
            "t_end=1.5",
            "output_dt=1e-3",
            "unbalance_kgm=0.0",
            "m_shaft=20.0",
            "c_ring_j_kgk=60",
            "h_ring_w_m2k=5000",
        ]
        + extra,
    )
    # the heavy shaft set down at full speed passes 200 MPa for a moment (its start-up transient, outside
    # the isoviscous film's validity); the balance it settles to is what this test compares
    with pytest.warns(params.AccuracyWarning, match="peak pressure reaches"):
        r = ru.runup(case, out=tmp_path / "s", progress=False, outside_validity="warn")
    ss = thermal.steady_state(case, 100000.0)
    end = lambda w: r.thermal(w, "temperature_c")[-1]
    assert end("inner") - 90.0 > 3.0  # a real rise, not the supply temperature
    assert abs(end("inner") - ss.temperature_inner_c) < 1e-4
    assert abs(end("outer") - ss.temperature_outer_c) < 1e-4
    assert abs(end("ring") - ss.temperature_ring_c) < 1e-4
    assert r.ring_speed_ratio[-1] == pytest.approx(ss.ring_speed_ratio, rel=1e-6)
    assert r.thermal("inner", "power_loss_w")[-1] == pytest.approx(ss.power_loss_inner_w, rel=1e-5)
    assert r.thermal("inner", "oil_flow_m3_s")[-1] == pytest.approx(ss.flow_inner_m3_s, rel=1e-5)
    assert r.thermal("outer", "mu_pa_s")[-1] == pytest.approx(ss.mu_outer_pa_s, rel=1e-5)
    # to what the ring's 1e-4 K move: alpha_ring R_ring,inner 1e-4 K = 5e-12 m, 3e-7 of the clearance
    assert r.thermal("inner", "clearance_m")[-1] == pytest.approx(ss.C_inner_m, rel=1e-6)
    if extra == ["thermal_growth=true"]:
        assert ss.C_inner_m > case.frb.geometry.C_inner * 1.001


def test_isothermal_limit_of_a_run_up(hot, tmp_path):
    """With an unlimited supply flow the films stay at the supply temperature and the run-up is the
    isothermal one at the oil's viscosity there (the same trajectory within the tolerance)."""
    lim = load_case("point_mass", OIL + ["shaft_speed_rpm=[0, 60000]", "output_dt=1e-4", "oil_supply_pressure_pa=1e13"])
    iso = load_case(
        "point_mass",
        [
            "shaft_speed_rpm=[0, 60000]",
            "output_dt=1e-4",
            f"mu_inner={hot.frb.geometry.mu_inner!r}",
            f"mu_outer={hot.frb.geometry.mu_outer!r}",
        ],
    )
    a = ru.runup(lim, t_end=1.0, out=tmp_path / "a", progress=False)
    b = ru.runup(iso, t_end=1.0, out=tmp_path / "b", progress=False)
    assert np.max(np.abs(a.y[:, 9:11])) < 1e-3
    assert a.y.shape[0] == b.y.shape[0]
    assert np.max(np.abs(a.ring_speed_ratio[1:] - b.ring_speed_ratio[1:])) < 1e-3 * np.nanmax(b.ring_speed_ratio)
    assert np.max(np.abs(a.eps_s_star - b.eps_s_star)) < 1e-2


def test_temperatures_rise_with_speed_and_the_ring_lags(hot, tmp_path):
    r = ru.runup(hot, out=tmp_path / "h", progress=False)
    ti, to, tr = (r.thermal(w, "temperature_c") for w in ("inner", "outer", "ring"))
    assert ti[0] == to[0] == tr[0] == 90.0
    assert ti[-1] > tr[-1] > to[-1] > 90.0
    ss = thermal.steady_state(hot, 60000.0)
    # the ring's heat capacity (m_r c_r = 1.3 J/K against 0.3 W/K) makes it lag its steady temperature
    assert tr[-1] < ss.temperature_ring_c - 0.5
    s = ru.load(tmp_path / "h")
    assert s.is_thermal and np.array_equal(s.y, r.y)
    ds = r.to_xarray(films=False)
    assert ds["inner_temperature_c"].attrs["units"] == "degC" and ds["dT_ring"].attrs["units"] == "K"
    from frbfast.analysis.summary import analyse

    th = analyse(r).summary["thermal"]
    assert th["inner"]["temperature_c"]["end"] == pytest.approx(ti[-1])
    assert th["oil"]["name"] == "5W-30"


def test_thermal_outputs_are_computed_once_for_all_their_readers(hot, tmp_path, monkeypatch):
    """A summary, a figure and an export read a dozen thermal columns: the model's thermal_along runs once for
    the outputs and once for the steps, each column what a fresh computation gives; an unpickled result computes
    its own."""
    import dataclasses
    import pickle

    from frbfast.analysis.summary import analyse

    r = ru.runup(hot, t_end=0.2, out=tmp_path / "h", progress=False)
    model = r.model
    calls = []

    def counted(*args):
        calls.append(args[0].size)
        return model.thermal_along(*args)

    counting = dataclasses.replace(model, thermal_along=counted)
    monkeypatch.setattr(type(r), "model", property(lambda self: counting))
    analyse(r)
    r.to_xarray(films=False)
    for which in ("inner", "outer"):
        for q in ("temperature_c", "power_loss_w"):
            r.thermal(which, q, at="steps")
    assert calls == [r.t.size, r.t_step.size]
    fresh = model.thermal_along(np.ascontiguousarray(r.t), np.ascontiguousarray(r.y), r._p, r.tab, 0)
    assert np.array_equal(r.thermal("outer", "oil_flow_m3_s"), fresh[0][:, 1, 3])
    assert np.array_equal(r.thermal("ring", "temperature_c"), fresh[1])
    pickle.loads(pickle.dumps(r)).thermal("inner", "mu_pa_s")
    assert len(calls) == 3
    assert r.at_bearing(0) is r  # one FRB: the run is seen there already, its outputs shared


def test_identical_input_gives_identical_output_and_resume(hot, tmp_path, monkeypatch):
    full = ru.runup(hot, t_end=0.4, out=tmp_path / "full", progress=False, chunk=1000)
    again = ru.runup(hot, t_end=0.4, out=tmp_path / "again", progress=False, chunk=1000)
    assert np.array_equal(full.y, again.y)
    interrupted_run(monkeypatch, hot, t_end=0.4, out=tmp_path / "cut", chunk=1000)
    resumed = ru.runup(hot, t_end=0.4, out=tmp_path / "cut", progress=False, chunk=1000, resume=True)
    assert np.array_equal(resumed.y, full.y)


def test_a_film_past_the_oils_range_stops_the_run_by_name(tmp_path):
    case = load_case(
        "point_mass",
        [
            "oil={kv40_mm2s=60.0, kv100_mm2s=11.0, density_15c_kg_m3=850.0, t_max_c=100.0}",
            "oil_supply_temperature_c=90",
            "shaft_speed_rpm=[0, 100000]",
            "output_dt=1e-4",
        ],
    )
    with pytest.raises(ru.RunupError, match=r"inner film \(shaft in ring\) reached \d+\.\d C.*t_max_c = 100") as e:
        ru.runup(case, out=tmp_path / "f", progress=False)
    reached_c = float(re.search(r"reached (\d+\.\d) C", str(e.value)).group(1))
    part = ru.load(e.value.store)
    # readable up to the step that crossed t_max_c (the monitor stops the run at the end of that step, so the
    # film is past 100 C by at most one step's heating; where in that step depends on the CPU's rounding)
    t_max = part.thermal("inner", "temperature_c").max()
    assert part.status == "failed" and 100.0 <= t_max <= reached_c + 0.05 and reached_c < 100.5


def test_thermal_jacobian(hot, tmp_path):
    """The fused evaluation's right-hand side is rhs_packed's; the mechanical rows match central
    differences in the mechanical columns as the point mass's do; the temperature columns of the loads
    (their viscosity scaling at a fixed lambda) within 1 % of each column's largest entry, and the heat
    balances' own entries (the balances without their motion terms, the flow's viscosity dependence
    left out) within 10 % (measured: 3 %); the ring's, exact."""
    from frbfast.models import point_mass_thermal as pmt

    r = ru.runup(hot, t_end=0.8, out=tmp_path / "j", progress=False)
    p = pmt.pack_params(hot)
    tab = ru.load_table(hot, "table")
    work = np.empty(pmt.N_WORK)
    model = registry.model_for(hot)  # the compiled functions of its film method
    n = pmt.N_STATE
    for k in (4000, 7999):
        t, y = float(r.t[k]), np.ascontiguousarray(r.y[k])
        f0 = np.empty(n)
        model.rhs(t, y, p, tab, work, f0)
        steps = 1.49e-8 * np.maximum(np.abs(y), 1e-10 + 1e-3 * np.abs(y))
        J, fused = np.empty((n, n)), np.full(n, np.nan)
        model.jac(t, y, fused, steps, p, tab, work, J)
        assert np.allclose(fused, f0, rtol=1e-12, atol=1e-12 * np.abs(f0).max())
        Jc = central_differences(model.rhs, t, y, p, tab, work, lambda j: 1e-5 * max(abs(y[j]), 1e-9) if j < 9 else 1e-3)
        for i in range(4, 9):
            assert np.abs(J[i, :9] - Jc[i, :9]).max() < 1e-4 * np.abs(Jc[i, :9]).max(), (k, i)
        for j in (9, 10):
            scale = np.abs(Jc[4:9, j]).max()
            assert scale > 0 and np.abs(J[4:9, j] - Jc[4:9, j]).max() < 1e-2 * scale, (k, j)
        for i in (9, 10, 11):
            assert J[i, i] == pytest.approx(Jc[i, i], rel=0.1), (k, i)
        assert J[11, 9] == pytest.approx(Jc[11, 9], rel=1e-6) and J[11, 10] == pytest.approx(Jc[11, 10], rel=1e-6)


def test_thermal_jacobian_where_the_table_does_not_serve_both_films(hot):
    """Where a film is centred (eps < 1e-6) or in a cell that the table's validity map sends to the exact
    solver, the Jacobian is the forward differences of the right-hand side, every row (the heat balances'
    too) bit for bit, and its fused right-hand side the right-hand side's own."""
    from frbfast.film import dispatch
    from frbfast.film.table_kernel import N_META
    from frbfast.models import frb
    from frbfast.models import point_mass as pmm
    from frbfast.models import point_mass_thermal as pmt

    model = registry.model_for(hot)
    p, tab = pmt.pack_params(hot), ru.load_table(hot, "table")
    t = 0.5
    ws = pmm.shaft_speed(pmm.speed_profile(p), t)[0]
    rng = np.random.default_rng(11)
    fl, out, d = np.empty(2 * pmt.NFP), np.empty(6), np.empty((6, 6))

    def state(eps_inner, eps_outer):
        return np.concatenate([point_mass_state(rng, p, ws, eps_inner, eps_outer), [25.0, 8.0, 12.0]])

    def film_codes(y):
        pmt.films_at(p, y, fl)  # the films at the state's temperatures
        st = frb.BearingState(*(float(v) for v in (y[0], y[1], y[4], y[5], ws, y[2], y[3], y[6], y[7], y[8])))
        films = ((fl[: pmt.NFP], frb.inner_motion), (fl[pmt.NFP :], frb.outer_motion))
        return {
            dispatch.calls_for(dispatch.METHOD_TABLE).jacobian(f, tab[:N_META], tab[N_META:], m(st), out, d) for f, m in films
        }

    one_flagged = {dispatch.JAC_TABLE, dispatch.JAC_TABLE_SPLINE_VALUES}
    flagged = next(y for y in (state(*rng.uniform(0.1, 0.9, 2)) for _ in range(500)) if film_codes(y) == one_flagged)
    centred = state(0.4, 5e-7)
    assert dispatch.JAC_NONE in film_codes(centred)
    for y in (flagged, centred):
        assert_jacobian_is_forward_differences(model, t, y, p, tab, 1.49e-8 * np.maximum(np.abs(y), 1e-10))


def test_cli_thermal_runup_writes_its_figure(tmp_path, capsys):
    from frbfast.cli import main

    rc = main(
        [
            "runup",
            "point_mass",
            "--set",
            "oil=5W-30",
            "--set",
            "oil_supply_temperature_c=90",
            "--set",
            "shaft_speed_rpm=[0, 30000]",
            "--set",
            "output_dt=1e-4",
            "--quiet",
            "--out",
            str(tmp_path / "c"),
        ]
    )
    assert rc == 0
    assert (tmp_path / "c" / "thermal.png").stat().st_size > 10000
    assert "temperatures (C), end / max" in capsys.readouterr().out
    import json

    s = json.loads((tmp_path / "c" / "summary.json").read_text())
    assert s["thermal"]["ring"]["temperature_c"]["end"] > 90.0


def test_a_thermal_rotor_of_two_masses_is_two_thermal_point_masses(tmp_path):
    """A 4-DOF matrix rotor of two uncoupled masses, each on its own thermal FRB (the second with a larger
    inner clearance), through the thermal rotor model (simplified Newton, kinematic rows eliminated, the
    temperatures in its systems) against the thermal point mass (full Newton, the temperatures as slow
    states) for each: the same motions and temperatures (rtol 1e-6, so that the two step sequences agree).
    On finite-length films, the turbocharger's, whose thermal models the other tests here compile too."""
    keys = OIL + ["rtol=1e-6", "shaft_speed_rpm=[0, 60000]", "film_model=finite"]
    pm1 = load_case("point_mass", keys)
    pm2 = load_case("point_mass", keys + ["C_inner=20e-6"])
    case = two_mass_rotor_case(pm1, pm2)
    r = ru.runup(case, t_end=0.6, dt=1e-4, out=tmp_path / "two", progress=False)
    assert r.is_thermal and r.meta["state_names"][-3:] == ["dT_inner2", "dT_outer2", "dT_ring2"]
    for k, pm_case in enumerate((pm1, pm2)):
        ref = ru.runup(pm_case, t_end=0.6, dt=1e-4, out=tmp_path / f"pm{k}", progress=False)
        rk = r.at_bearing(k)
        for name in ru.STATE_NAMES:
            u, v = ref.state(name), rk.state(name)
            assert np.abs(u - v).max() <= 1e-5 * np.abs(u).max() + 1e-15, (k, name)
        for w in ("inner", "outer", "ring"):
            u, v = ref.thermal(w, "temperature_c"), rk.thermal(w, "temperature_c")
            assert np.abs(u - v).max() <= 1e-5 * (np.abs(u - 90.0).max() + 1e-3), (k, w)
        assert rk.thermal("inner", "temperature_c")[-1] > 90.2  # a rise the comparison sees
    d = r.at_bearing(0).thermal("inner", "temperature_c") - r.at_bearing(1).thermal("inner", "temperature_c")
    assert np.abs(d).max() > 0.1  # different FRBs, different heat


def test_the_turbocharger_with_an_oil(tmp_path, capsys):
    """The bundled turbocharger with 5W-30 (every FRB thermal): runs, each FRB's temperatures in its own
    summary block and figure; an FRB entry that sets a viscosity under an oil is refused by name."""
    from frbfast import params
    from frbfast.cli import main

    rc = main(
        [
            "runup",
            "turbocharger",
            "--set",
            "oil=5W-30",
            "--set",
            "oil_supply_temperature_c=90",
            "--t-end",
            "0.3",
            "--quiet",
            "--out",
            str(tmp_path / "tc"),
        ]
    )
    assert rc == 0
    import json

    s = json.loads((tmp_path / "tc" / "summary.json").read_text())
    assert [b["thermal"]["inner"]["temperature_c"]["end"] > 90.0 for b in s["bearings"]] == [True, True]
    assert (tmp_path / "tc" / "thermal_frb2.png").stat().st_size > 10000
    with pytest.raises(params.ParameterError, match="sets a viscosity, but the case has an oil"):
        load_case(
            "turbocharger",
            {
                "oil": "5W-30",
                "oil_supply_temperature_c": 90.0,
                "frbs": [{"name": "a", "z": 0.01, "mu_inner": 0.01}, {"name": "b", "z": 0.03}],
            },
        )
