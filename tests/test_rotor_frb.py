"""A matrix rotor on one FRB: against the point-mass model, reduced against full, its Jacobian,
the linearised bearing and the demonstrator case."""

import json
from dataclasses import replace

import numpy as np
import pytest

import frbfast.runup as ru
from frbfast.models import registry
from frbfast.cases import build, case_keys, from_toml, load_case, raw_case, to_toml
from frbfast.models import beam as B
from frbfast import linear
from frbfast import params
from frbfast.models import beam_case, rotor_case, rotor_frb
from runup_helpers import central_differences, two_mass_rotor_case


def _jeffcott_as_matrices(pm_case):
    """The point-mass shaft written as a 2-DOF matrix rotor (mass only, journal = the mass)."""
    m = pm_case.shaft.m_shaft
    rot = B.from_matrices(
        np.diag([m, m]),
        np.zeros((2, 2)),
        bearing_dof=[("x", "y")],
        dof=["x", "y"],
        gravity=[m, 0.0],
        unbalance_x=[1.0, 0.0],
        unbalance_y=[0.0, 1.0],
    )
    return rotor_frb.RotorCase(
        name=pm_case.name,
        rotor=rot,
        frbs=pm_case.frbs,
        unbalance_scale=pm_case.shaft.unbalance_kgm,
        **rotor_frb.run_options_of(pm_case),
    )


def test_a_matrix_rotor_reproduces_the_point_mass_model(tmp_path):
    """The same equations through two models: the same right-hand side on the point mass's trajectory, to
    rounding; integrated the same way (the simplified Newton iteration, the rotor's default), the same
    trajectory to 1e-5 of each state's largest value (measured: 2e-6) and the inner film's force, a steeper
    function of the state, to 3e-5 (measured: 7e-6). Not to rounding: where a film is
    centred, as at the start, the point mass's Jacobian differences its whole right-hand side and the
    rotor's differences film by film, so their Newton matrices and step sequences differ there."""
    pm_case, rot_case = load_case("point_mass"), _jeffcott_as_matrices(load_case("point_mass"))
    a = ru.runup(pm_case, t_end=0.3, dt=1e-4, out=tmp_path / "pm", progress=False, newton="simplified")
    b = ru.runup(rot_case, t_end=0.3, dt=1e-4, out=tmp_path / "rot", progress=False)
    assert b.y.shape[1] == 9 and b.meta["state_names"][:2] == ["x", "y"]
    ma, mb = registry.model_for(pm_case), registry.model_for(rot_case)
    pa, pb = ma.pack_params(), mb.pack_params()
    tab = ru.load_table(pm_case, "table")
    la, lb = list(ma.layout), list(mb.layout)
    fa, fb, yb = np.empty(9), np.empty(9), np.empty(9)
    for k in range(100, 3001, 100):
        yb[lb] = a.y[k, la]
        ma.rhs(float(a.t[k]), np.ascontiguousarray(a.y[k]), pa, tab, np.empty(ma.n_work), fa)
        mb.rhs(float(a.t[k]), yb, pb, tab, np.empty(mb.n_work), fb)
        assert np.allclose(fb[lb], fa[la], rtol=1e-12, atol=1e-12 * np.abs(fa).max()), k
    for name in ru.STATE_NAMES:
        u, v = a.state(name), b.state(name)
        assert np.abs(u - v).max() <= 1e-5 * np.abs(u).max() + 1e-15, name
    assert np.allclose(a.film("inner", "force_n", at="outputs"), b.film("inner", "force_n", at="outputs"), rtol=3e-5, atol=1e-9)


def test_rotor_jacobian_matches_central_differences(tmp_path):
    case = beam_case.from_spec(load_case("demonstrator"), n_modes=4)
    r = ru.runup(case, t_end=0.2, dt=1e-3, out=tmp_path / "j", progress=False)
    p = rotor_frb.pack_params(case)
    tab = ru.load_table(case, "table")
    work = np.empty(rotor_frb.N_WORK)
    model = registry.model_for(case)  # the compiled functions of its film method
    N = case.n_state
    for k in (60, 199):
        t, y = float(r.t[k]), np.ascontiguousarray(r.y[k])
        f0 = np.empty(N)
        model.rhs(t, y, p, tab, work, f0)
        steps = 1.49e-8 * np.maximum(np.abs(y), 1e-10 + 1e-3 * np.abs(y))
        J = np.empty((N, N))
        model.jac(t, y, f0, steps, p, tab, work, J)
        Jc = central_differences(model.rhs, t, y, p, tab, work, lambda j: 1e-5 * max(abs(y[j]), 1e-9))
        for i in range(N):
            assert np.abs(J[i] - Jc[i]).max() <= 1e-4 * np.abs(Jc[i]).max() + 1e-300, (k, i)


def test_reduced_demonstrator_reproduces_the_full_one(tmp_path):
    spec = load_case("demonstrator")
    full, red = beam_case.from_spec(spec, n_modes=0), beam_case.from_spec(spec, n_modes=8)
    assert full.rotor.n == 38 and red.rotor.n == 10
    lf, _ = linear.linearised(full, 20000.0)
    lr, _ = linear.linearised(red, 20000.0)
    ff = lf.modes(20000.0 * np.pi / 30, n_modes=6)[0]
    fr = lr.modes(20000.0 * np.pi / 30, n_modes=6)[0]
    assert np.all(np.abs(fr - ff) / ff < 5e-3)
    a = ru.runup(full, t_end=0.3, dt=1e-4, out=tmp_path / "f", progress=False)
    b = ru.runup(red, t_end=0.3, dt=1e-4, out=tmp_path / "r", progress=False)
    C = spec.shared.frb.geometry.C_inner
    for name in ("x_s", "y_s", "x_r", "y_r"):
        assert np.abs(a.state(name) - b.state(name)).max() < 0.01 * C, name
    assert np.nanmax(np.abs(a.ring_speed_ratio[100:] - b.ring_speed_ratio[100:])) < 1e-3


def test_linearised_bearing_carries_the_static_load_and_whirl_is_unstable():
    case = beam_case.from_spec(load_case("demonstrator"), n_modes=8)
    load = linear.bearing_static_load(case.rotor)
    # statics of a hinge + one bearing: the reaction is the moment of the weight about the hinge
    rot0 = beam_case.from_spec(load_case("demonstrator"), n_modes=0).rotor
    assert load == pytest.approx(linear.bearing_static_load(rot0), rel=1e-9)
    lin, (eq,) = linear.linearised(case, 30000.0)
    assert eq.load_inner_n == pytest.approx(load, rel=1e-6)
    f, z, d, _ = lin.modes(30000.0 * np.pi / 30, n_modes=6)
    ws_hz = 500.0
    # the subsynchronous forward whirl of the shaft in the ring is unstable (the run-up's whirl)
    sub = [(fi, zi) for fi, zi, di in zip(f, z, d) if di == "forward" and 0.3 * ws_hz < fi < 0.5 * ws_hz]
    assert sub and all(zi < 0 for _, zi in sub)


def test_demonstrator_cli_runup_and_campbell(tmp_path, capsys):
    from frbfast.cli import main

    assert (
        main(
            [
                "runup",
                "demonstrator",
                "--t-end",
                "0.4",
                "--out",
                str(tmp_path / "d"),
                "--quiet",
                "--no-plots",
                "--whirl-hz",
                "150",
            ]
        )
        == 0
    )
    s = json.loads((tmp_path / "d" / "summary.json").read_text())
    assert s["case"] == "demonstrator" and s["rpm_range"][1] >= 9000
    assert main(["campbell", "demonstrator", "--points", "3", "--rpm-max", "30000", "--out", str(tmp_path / "c")]) == 0
    cb = json.loads((tmp_path / "c" / "campbell.json").read_text())
    assert len(cb["rpm"]) == 3 and (tmp_path / "c" / "campbell.png").stat().st_size > 10000
    assert all(len(b["freq_hz"]) == 3 for b in cb["branches"])
    assert set(cb["bearing_coefficients"]["frbs"][0]) == {"inner", "outer"}
    assert main(["campbell", "point_mass"]) == 2
    assert "needs a rotor case" in capsys.readouterr().err


def test_two_frbs_on_two_independent_masses_are_two_point_mass_runs(tmp_path):
    """A 4-DOF matrix rotor of two uncoupled masses, each on its own FRB (the second FRB with a
    larger inner clearance): each journal and ring moves as the point-mass model with that FRB
    (at rtol 1e-6, so that the different step sequences of the 18- and 9-state systems agree)."""
    pm1 = load_case("point_mass", {"rtol": 1e-6})
    pm2 = load_case("point_mass", {"C_inner": 20e-6, "rtol": 1e-6})
    case = two_mass_rotor_case(pm1, pm2)
    assert case.n_state == 2 * 4 + 2 * 5
    r = ru.runup(case, t_end=0.2, dt=1e-4, out=tmp_path / "two", progress=False)
    for k, pm_case in enumerate((pm1, pm2)):
        ref = ru.runup(pm_case, t_end=0.2, dt=1e-4, out=tmp_path / f"pm{k}", progress=False)
        rk = r.at_bearing(k)
        for name in ru.STATE_NAMES:
            u, v = ref.state(name), rk.state(name)
            assert np.abs(u - v).max() <= 1e-5 * np.abs(u).max() + 1e-15, (k, name)
        assert np.allclose(
            rk.film("inner", "force_n", at="outputs"), ref.film("inner", "force_n", at="outputs"), rtol=1e-4, atol=1e-9
        )
    assert np.abs(r.at_bearing(0).eps_s_star - r.at_bearing(1).eps_s_star).max() > 0.01  # different FRBs
    # the run is seen at FRB 1 already: that view is the run itself (its film outputs computed once), FRB 2's its own
    assert r.at_bearing(0) is r and r.at_bearing(1) is not r and r.at_bearing(1).at_bearing(1).bearing == 1
    lin, eqs = linear.linearised(case, 30000.0)
    assert len(eqs) == 2 and lin.n == 4 + 4 and lin.dof[-4:] == ["ring1.x", "ring1.y", "ring2.x", "ring2.y"]


def test_a_rotor_case_is_its_frbs_and_what_they_share():
    """A rotor case is its rotor, one FRB record per journal (geometry, ring, oil) and what the FRBs
    share as its own fields (the run, the formulation, drag, gravity, the run-up term); with_options
    changes those and keeps the spec that run stores record in step, and nothing reaches an FRB."""
    spec = load_case("demonstrator")
    case = beam_case.from_spec(spec)
    assert case.run == spec.shared.run and case.options == spec.shared.options and case.frbs == (spec.shared.frb,)
    assert case.unbalance_scale == spec.unbalance_kgm
    with pytest.raises(AttributeError):
        _ = case.geometry  # an FRB's, not the rotor's: case.frbs[k].geometry
    tight = case.with_options(rtol=1e-5, drag=False)
    assert tight.run.rtol == 1e-5 and not tight.drag and tight.frbs == case.frbs
    assert tight.spec.shared.run.rtol == 1e-5 and not tight.spec.shared.drag
    untangential = case.with_options(unbalance_tangential=False)
    assert untangential.spec.shared.unbalance_tangential is False and untangential.unbalance_tangential is False
    with pytest.raises(params.ParameterError, match="not a run option"):
        case.with_options(C_inner=1e-5)
    shared = dict(rotor_frb.run_options_of(spec.shared), run=replace(spec.shared.run, rtol=1e-4))
    own = rotor_frb.RotorCase(name="x", rotor=case.rotor, frbs=case.frbs, **shared)
    assert own.run.rtol == 1e-4 and own.run.atol == spec.shared.run.atol
    assert case.with_options(run=own.run, atol=1e-9).run == replace(own.run, atol=1e-9)
    with pytest.raises(params.ParameterError, match="1 bearing journals but 2 FRBs"):
        rotor_frb.RotorCase(name="x", rotor=case.rotor, frbs=case.frbs * 2, **shared)
    with pytest.raises(params.ParameterError, match="expected one frbfast.params.FRB"):
        rotor_frb.RotorCase(name="x", rotor=case.rotor, frbs=(spec.shared,), **shared)
    # one check for the run settings of both kinds of case (params.RunSettings) and one for their options
    # (params.check_case_options): the same limits
    for bad, words in (
        ({"rectangle_points": 10**6}, "rectangle_points = 1000000"),
        ({"rtol": 0.5}, "rtol = 0.5"),
        ({"drag": "yes"}, "drag = 'yes'"),
        ({"output_dt": -1.0}, "output_dt = -1"),
    ):
        with pytest.raises(params.ParameterError, match=words):
            case.with_options(**bad)
        with pytest.raises(params.ParameterError, match=words):
            spec.shared.with_options(**bad)


def test_a_rotor_spec_is_its_shared_keys_its_rotor_and_its_frb_entries():
    """A rotor case file's spec holds the keys its FRBs share as one record (params.Shared: the FRB keys at
    the top level, the run, the formulation) beside the rotor's data and the FRB entries: no point-mass shaft.
    Each FRB is the shared FRB with its entry's own keys; the spec, a finite-element case's too, goes to its
    case keys and back unchanged, and its changed run reaches the keys a store records."""
    raw, label = raw_case("turbocharger")
    raw = dict(raw, oil="5W-30", oil_supply_temperature_c=90.0)
    raw["frbs"] = [raw["frbs"][0], dict(raw["frbs"][1], m_ring=4e-3, C_outer=6e-5, shaft_temperature_c=150.0)]
    spec = build(label, raw)
    assert isinstance(spec.shared, params.Shared) and not hasattr(spec, "bearing")
    assert spec.run is spec.shared.run
    first, second = spec.frb_records()
    assert first == replace(spec.shared.frb, geometry=replace(spec.shared.frb.geometry, R_shaft=spec.frbs[0]["R_shaft"]))
    assert second.ring == replace(spec.shared.frb.ring, m_ring=4e-3) and second.geometry.C_outer == 6e-5
    assert second.thermal.oil == spec.shared.frb.thermal.oil and second.thermal != spec.shared.frb.thermal
    for s in (spec, load_case("demonstrator")):
        keys = case_keys(s)
        assert "m_shaft" not in keys
        assert from_toml(s.name, to_toml(keys)) == s
    tight = rotor_case.build(spec).with_options(rtol=1e-5, unbalance_tangential=False).spec
    assert case_keys(tight)["rtol"] == 1e-5 and case_keys(tight)["unbalance_tangential"] is False
    demo = load_case("demonstrator", ["unbalance_kgm=2e-5"])
    assert demo.unbalance_kgm == 2e-5 and beam_case.from_spec(demo).unbalance_scale == 2e-5


def test_a_users_three_segment_shaft_is_not_given_the_demonstrators_split(tmp_path):
    """The thesis's element split fits the demonstrator's segment lengths only: another three-segment shaft
    (its journal segment 30 mm, not 45) is meshed in equal elements of at most 10 mm per segment and needs
    its FRB's node; its run-up runs."""
    segs = [[60e-3, 4e-3], [6e-3, 6e-3], [30e-3, 3e-3]]
    with pytest.raises(params.ParameterError, match="bearing_node"):
        beam_case.from_spec(load_case("demonstrator", {"segments": segs}))
    case = beam_case.from_spec(load_case("demonstrator", {"segments": segs, "bearing_node": 9}))
    assert len(case.rotor.z) - 1 == 6 + 1 + 3  # 6 x 10 mm, 1 x 6 mm, 3 x 10 mm
    assert np.allclose(np.diff(case.rotor.z), [0.01] * 6 + [0.006] + [0.01] * 3)
    assert case.rotor.z[9] == pytest.approx(0.086) and "finite-element shaft" in case.rotor.description
    r = ru.runup(case, t_end=0.02, out=tmp_path / "u.zarr", progress=False)
    assert r.status == "complete"
    demo = beam_case.from_spec(load_case("demonstrator"))  # the demonstrator keeps the thesis's split
    assert np.allclose(np.diff(demo.rotor.z) * 1e3, [15.425] * 4 + [6.0] + [17.5, 5.0, 5.0, 17.5])
