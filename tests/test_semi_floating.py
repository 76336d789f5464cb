"""Semi-floating ring bearings (ring_rotation = "locked"): the squeeze-film damper's closed forms, a locked
ring's spin held at zero through a run-up, its pin torque against an independent film evaluation, its
steady operating point and its heating, the bundled cases and their keys."""

import math

import numpy as np
import pytest

import frbfast.runup as ru
from frbfast import equilibrium, film, params, thermal
from frbfast.cases import case_keys, from_toml, load_case, to_toml

MU, R, C = 0.012, 5.5e-3, 36e-6  # the thesis's outer film (table 4.3)
W_WHIRL = 2 * math.pi * 300.0  # rad/s, a centred circular orbit's whirl speed
EPS = (0.1, 0.3, 0.5, 0.7, 0.9)


def _orbit(eps, L, **kw):
    """The film with the inner body on a centred circular orbit, radius eps C, whirling at W_WHIRL, neither
    surface turning: at (eps C, 0) moving along +y (F_r = fx, F_t = fy)."""
    r = film.evaluate(clearance=C, length=L, radius=R, viscosity=MU, dx=eps * C, dy=0.0, vx=0.0, vy=eps * C * W_WHIRL, **kw)
    return float(r.fx), float(r.fy)


def _closed_forms(eps, L):
    """The short squeeze-film damper on a centred circular orbit (San Andres; Vance, Rotordynamics of
    Turbomachinery, 1988, ch. 5): full film F_r = 0, F_t = -pi mu R L^3 eps w / (C^2 (1 - eps^2)^1.5);
    half (pi) film F_r = -2 mu R L^3 eps^2 w / (C^2 (1 - eps^2)^2), F_t half the full film's."""
    ft_full = -math.pi * MU * R * L**3 * eps * W_WHIRL / (C**2 * (1 - eps**2) ** 1.5)
    fr_half = -2 * MU * R * L**3 * eps**2 * W_WHIRL / (C**2 * (1 - eps**2) ** 2)
    return ft_full, fr_half


@pytest.mark.parametrize("method, tol", [("exact", 1e-12), ("table", 1e-4), ("rectangle", 1e-2)])
def test_squeeze_film_forces_match_the_short_dampers_closed_forms(method, tol):
    """Half film: cavitation at 0 Pa absolute under a 0 Pa edge (the pi film); full film: an edge pressure
    so high that no point cavitates. Each method within its own accuracy (the rectangle rule's 100 points)."""
    L = 7e-3
    for eps in EPS:
        ft_full, fr_half = _closed_forms(eps, L)
        fr, ft = _orbit(eps, L, method=method, cavitation_margin=0.0)
        assert fr == pytest.approx(fr_half, rel=tol) and ft == pytest.approx(ft_full / 2, rel=tol), eps
        fr, ft = _orbit(eps, L, method=method, cavitation_margin=1e9, edge_pressure=1e9)
        assert abs(fr) < 1e-9 * abs(ft_full) and ft == pytest.approx(ft_full, rel=tol), eps


def test_the_finite_squeeze_film_approaches_the_short_one_as_l_over_d_falls():
    """The finite-length film (its table) carries less than the short film, whose end flow it
    overestimates, and tends to it as L/D falls: the ratio grows monotonically over L/D 1.2 .. 0.4."""
    for eps in (0.3, 0.6):
        ratios = []
        for ld in (1.2, 1.0, 0.8, 0.6, 0.5, 0.4):
            L = 2 * R * ld
            ft_full, fr_half = _closed_forms(eps, L)
            fr, ft = _orbit(eps, L, method="table", film_model="finite", cavitation_margin=0.0)
            ratios.append((fr / fr_half, ft / (ft_full / 2)))
        ratios = np.array(ratios)
        assert np.all(ratios < 1.0) and np.all(ratios > 0.3)
        assert np.all(np.diff(ratios, axis=0) > 0), ratios
        assert ratios[-1].min() > 0.8  # at L/D 0.4 within 20 % of the short film


@pytest.fixture(scope="module")
def locked_run(tmp_path_factory):
    case = load_case("semi_floating_point_mass", ["t_end=0.6"])
    return ru.runup(case, out=tmp_path_factory.mktemp("sfrb") / "run.zarr", progress=False)


def test_a_locked_rings_spin_stays_exactly_zero(locked_run):
    r = locked_run
    assert r.status == "complete" and r.t[-1] == pytest.approx(0.6)
    assert np.all(r.state("w_r") == 0.0) and np.all(r.state("w_r", at="steps") == 0.0)
    assert np.all(r.ring_speed_ratio[r.shaft_speed > 0] == 0.0)
    assert r.state("x_r").max() > 0.1 * r.case.frb.geometry.C_outer  # while the ring moves in its plane


def test_the_pin_torque_equals_the_films_torque_on_the_ring(locked_run):
    """The pin torque the result reports against both films evaluated by the exact solver at the same
    steps (torque of the inner film on its outer body, the ring, and of the outer film on its inner body)."""
    r = locked_run
    g, o = r.case.frb.geometry, r.case.options
    k = np.linspace(len(r.t_step) // 10, len(r.t_step) - 1, 7).astype(int)
    s = {n: r.state(n, at="steps")[k] for n in ("x_s", "y_s", "x_r", "y_r", "vx_s", "vy_s", "vx_r", "vy_r")}
    ws = r.step_shaft_speed_rpm[k] * params.RPM
    kw = dict(
        cavitation_margin=o.cavitation_margin,
        edge_pressure=o.edge_pressure,
        wedge=o.wedge,
        shear=o.shear,
        torque=o.torque,
        method="exact",
    )
    inner = film.evaluate(
        clearance=g.C_inner,
        length=g.L_inner,
        radius=g.R_shaft + g.C_inner / 2,
        viscosity=g.mu_inner,
        dx=s["x_s"] - s["x_r"],
        dy=s["y_s"] - s["y_r"],
        vx=s["vx_s"] - s["vx_r"],
        vy=s["vy_s"] - s["vy_r"],
        w_inner=ws,
        w_outer=0.0,
        **kw,
    )
    outer = film.evaluate(
        clearance=g.C_outer,
        length=g.L_outer,
        radius=g.R_ring_outer + g.C_outer / 2,
        viscosity=g.mu_outer,
        dx=s["x_r"],
        dy=s["y_r"],
        vx=s["vx_r"],
        vy=s["vy_r"],
        w_inner=0.0,
        w_outer=0.0,
        **kw,
    )
    films_on_ring = inner.torque_outer + outer.torque_inner
    # the outer film's torque is its pressure-gradient shear alone (no surface turns there): small, not zero
    assert np.all(np.abs(outer.torque_inner) < 0.01 * np.abs(inner.torque_outer))
    assert np.allclose(r.pin_torque_nm[k], -films_on_ring, rtol=1e-3, atol=0.0)
    assert np.all(r.pin_torque_nm[k] < 0.0)  # the shaft drags the ring along +z: the pin holds it back


def test_a_floating_ring_has_no_pin_torque(locked_run, tmp_path):
    r = ru.runup(load_case("point_mass", ["t_end=0.05"]), out=tmp_path / "f.zarr", progress=False)
    with pytest.raises(params.ParameterError, match="no pin"):
        _ = r.pin_torque_nm


def test_the_locked_rings_operating_point_centres_the_ring_and_balances_the_shaft():
    """The inner film alone carries the shaft's weight (checked by the exact solver at the point found);
    the ring is still and centred (a squeeze-film damper carries no static load)."""
    case = load_case("semi_floating_point_mass")
    for rpm in (5000.0, 60000.0):
        eq = equilibrium.solve(case, rpm)
        assert eq.ring_speed_ratio == 0.0 and eq.eps_outer == 0.0 and eq.ring_position_m == (0.0, 0.0)
        g, o = case.frb.geometry, case.options
        (xs, ys) = eq.shaft_position_m
        f = film.evaluate(
            clearance=g.C_inner,
            length=g.L_inner,
            radius=g.R_shaft + g.C_inner / 2,
            viscosity=g.mu_inner,
            dx=xs,
            dy=ys,
            w_inner=rpm * params.RPM,
            w_outer=0.0,
            cavitation_margin=o.cavitation_margin,
            edge_pressure=o.edge_pressure,
            wedge=o.wedge,
            shear=o.shear,
            torque=o.torque,
            method="exact",
        )
        weight = case.shaft.m_shaft * case.gravity
        fx = float(f.fx) + (float(f.drag_x) if case.drag else 0.0)
        fy = float(f.fy) + (float(f.drag_y) if case.drag else 0.0)
        assert fx == pytest.approx(-weight, rel=1e-6) and abs(fy) < 1e-6 * weight


def test_a_locked_rings_inner_film_runs_hotter():
    """Sheared at the full shaft speed against a still ring, a locked ring's inner film loses more power and
    runs hotter than a floating ring's at the same speed and oil; its outer film, a pure squeeze film at
    rest, loses none."""
    sets = ["oil=5W-30", "oil_supply_temperature_c=90", "torque=full"]
    fl = thermal.steady_state(load_case("point_mass", sets), 150000)
    lk = thermal.steady_state(load_case("point_mass", sets + ["ring_rotation=locked"]), 150000)
    assert lk.mechanics.ring_speed_ratio == 0.0 and fl.mechanics.ring_speed_ratio > 0.05
    assert lk.mechanics.power_loss_inner_w > 1.05 * fl.mechanics.power_loss_inner_w
    assert lk.temperature_inner_c > fl.temperature_inner_c + 1.0
    assert abs(lk.mechanics.power_loss_outer_w) < 1e-12 * lk.mechanics.power_loss_inner_w


def test_a_rotor_on_two_locked_rings_keeps_both_spins_at_zero(tmp_path):
    r = ru.runup(load_case("turbocharger_sfrb", ["t_end=0.05"]), out=tmp_path / "t.zarr", progress=False)
    for k in range(2):
        rk = r.at_bearing(k)
        assert rk.ring_locked and np.all(rk.state("w_r") == 0.0) and np.all(rk.state("w_r", at="steps") == 0.0)
    assert r.meta["formulation"]["ring_rotation"] == ["locked", "locked"]


def test_ring_rotation_is_a_checked_case_key_that_round_trips():
    case = load_case("semi_floating_point_mass")
    assert case.frb.ring.locked and case.frb.ring.spin_inertia == math.inf and case.describe()["ring_rotation"] == "locked"
    back = from_toml(case.name, to_toml(case_keys(case)))
    assert back == case
    assert "ring_rotation" not in case_keys(load_case("point_mass"))  # the default is not written
    with pytest.raises(params.ParameterError, match="ring_rotation.*floating.*locked"):
        load_case("point_mass", ["ring_rotation=pinned"])
    spec = load_case("turbocharger", ['frbs=[{name = "a", z = 36e-3, ring_rotation = "locked"}, {name = "b", z = 64e-3}]'])
    assert [c.ring.ring_rotation for c in spec.frb_records()] == ["locked", "floating"]


def test_compare_runs_both_cases_and_writes_their_headlines(tmp_path, capsys):
    import json

    from frbfast.cli import main

    assert main(["compare", "point_mass", "semi_floating_point_mass", "--t-end", "0.3", "--out", str(tmp_path), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "point_mass: (floating ring bearing" in text and "semi_floating_point_mass: (semi-floating" in text
    doc = json.loads((tmp_path / "compare.json").read_text())
    a, b = (r["headline"] for r in doc["runs"])
    assert a["bearing_kind"] == "floating ring bearing" and "ring_speed_ratio" in a and "pin_torque_max_nm" not in a
    assert b["bearing_kind"] == "semi-floating ring bearing" and b["pin_torque_max_nm"] > 0
    assert (tmp_path / "a" / "run.zarr").exists() and (tmp_path / "b" / "summary.json").exists()
    assert (tmp_path / "compare.png").stat().st_size > 10_000
    assert main(["compare", "point_mass", "point_mass", "--set-b", "ring_rotation=pinned", "--out", str(tmp_path / "x")]) == 2
    assert "ring_rotation" in capsys.readouterr().err and not (tmp_path / "x").exists()


@pytest.mark.parametrize(
    "sets",
    [["film=exact"], ["film_model=finite"], ["film_model=short_flux_continuous", "film=rectangle"]],
    ids=["exact", "finite", "short flux-continuous"],
)
def test_every_film_model_and_method_keeps_a_locked_ring_still(sets, tmp_path):
    """Every film model (short, finite, short flux-continuous) and every evaluation method (the exact solver,
    the finite table, the rectangle rule; the short film's table in the tests above) with the ring locked:
    its spin stays zero and its pin torque finite. Each is a model compiled of its own: the rectangle rule
    is run with the flux-continuous profile only, which has no other method."""
    r = ru.runup(load_case("semi_floating_point_mass", sets), t_end=0.01, out=tmp_path / "r.zarr", progress=False)
    assert r.status == "complete" and np.all(r.state("w_r") == 0.0) and np.all(r.state("w_r", at="steps") == 0.0)
    assert np.all(np.isfinite(r.pin_torque_nm)) and r.state("x_s").max() > 0.0
