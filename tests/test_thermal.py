"""Oils and the lumped thermal FRB model (frbfast.oils, frbfast.thermal; docs/frb-model.md sections 7, 11)."""

import math
from dataclasses import replace

import numpy as np
import pytest

from frbfast import equilibrium, linear, oils, params, thermal
from frbfast.cases import load_case
from frbfast.cli import main as cli_main

OIL_KEYS = ["oil=5W-30", "oil_supply_temperature_c=90"]


@pytest.fixture(scope="module")
def case():
    return load_case("point_mass")


@pytest.fixture(scope="module")
def th():
    return thermal.ThermalModel("5W-30", 90.0)


def _isothermal(case, mu):
    return case.with_options(geometry=replace(case.frb.geometry, mu_inner=mu, mu_outer=mu))


# ------------------------------------------------------------------------------------ oils


def test_walther_line_passes_through_the_data_sheet_points():
    o = oils.Oil.from_points(68.0, 10.5, 860.0)
    assert o.kinematic_viscosity(40.0) * 1e6 == pytest.approx(68.0, rel=1e-12)
    assert o.kinematic_viscosity(100.0) * 1e6 == pytest.approx(10.5, rel=1e-12)
    # between and beyond the points: a straight line in (log T, log log Z), monotone falling
    t = np.linspace(0.0, 150.0, 31)
    nu = np.array([o.kinematic_viscosity(x) * 1e6 for x in t])
    assert np.all(np.diff(nu) < 0)
    ll = np.log10(np.log10([oils.walther_z(v) for v in nu]))
    lt = np.log10(t + oils.C_TO_K)
    fit = np.polyfit(lt, ll, 1)
    # to the closeness of D341's forward and inverse correction terms (near 5 mm^2/s at the 150 C end;
    # see the next test), not to rounding
    assert np.max(np.abs(np.polyval(fit, lt) - ll)) < 1e-9


def test_walther_fit_against_an_independent_d341_calculation():
    """An intermediate value computed by someone else's ASTM D341 implementation: the worked example of
    olezol.com's "Viscosity-temperature extrapolation (ASTM D341)" page (an SAE 140 gear oil, 404 mm^2/s
    at 40 C and 28 mm^2/s at 100 C: 132.126 mm^2/s at 60 C, printed to 3 decimals). A check of the
    relation and its constants, not of any engine oil's data (no data sheet reachable here gives
    intermediate temperatures)."""
    o = oils.Oil.from_points(404.0, 28.0, 900.0)
    assert o.kinematic_viscosity(60.0) * 1e6 == pytest.approx(132.126, abs=5e-4)


def test_d341_low_viscosity_terms_invert():
    """Z(nu) and nu(Z) of ASTM D341 are inverse to within the closeness of its two correction terms (each
    a fit of the other): measured 2.4e-4 relative below 3 mm^2/s, 3e-6 from 3 to 5, 1.4e-11 from 5 to 10,
    exact above. Engine oils in a bearing stay above 3 mm^2/s (5W-30 at 160 C: about 4)."""
    for lo, hi, rel in ((0.3, 3.0, 3e-4), (3.0, 5.0, 4e-6), (5.0, 10.0, 1e-10), (10.0, 1e4, 1e-15)):
        for nu in np.geomspace(lo, hi, 200):
            assert abs(oils.walther_nu(oils.walther_z(nu)) - nu) <= rel * nu


def test_density_and_dynamic_viscosity():
    o = oils.oil("5W-30-thesis")  # the thesis's rounded values
    assert o.density_at(15.0) == 850.0
    assert o.density_at(115.0) == pytest.approx(850.0 * (1 - 6.5e-4 * 100.0), rel=1e-15)
    assert o.viscosity(100.0) == pytest.approx(o.density_at(100.0) * 11.0e-6, rel=1e-12)
    # the thesis's hand-set 12 mPa s is this oil near 86 C (a plausible oil temperature for its runs)
    assert 80.0 < o.temperature_of_viscosity(12e-3) < 92.0
    assert o.viscosity(o.temperature_of_viscosity(12e-3)) == pytest.approx(12e-3, rel=1e-8)


def test_catalogue_entries_hold_their_product_pages():
    """Each SAE grade's entry is its named page's numbers; a density given at 15.6 C is met there."""
    pages = {
        "0W-20": (44.8, 8.7, 841.0),
        "5W-30": (61.7, 11.0, 855.0),
        "10W-40": (96.0, 14.4, 877.0),
        "15W-40": (110.0, 14.65, 876.0),
    }
    for name, (kv40, kv100, rho) in pages.items():
        o = oils.oil(name)
        assert (o.kv40_mm2s, o.kv100_mm2s) == (kv40, kv100) and "product page" in o.source, name
        t = 15.6 if name in ("0W-20", "5W-30") else 15.0
        assert o.density_at(t) == pytest.approx(rho, rel=1e-12), name
        assert o.kinematic_viscosity(40.0) == pytest.approx(kv40 * 1e-6, rel=1e-12)
        assert o.kinematic_viscosity(100.0) == pytest.approx(kv100 * 1e-6, rel=1e-12)


# The low-shear Walther line at 150 C against the page's HTHS viscosity (150 C, 1e6 /s, ASTM D4683). A
# polymer-thickened multigrade shear-thins, so the line lies above HTHS on every page; measured
# (mu_150 / HTHS): 0W-20 1.11, 15W-40 1.05, within 15 %; 5W-30 1.19 and 10W-40 1.22, whose pages' HTHS sit
# further below their low-shear viscosity (their viscosity-index improvers thin more at 1e6 /s).
WITHIN_15_PERCENT = ("0W-20", "15W-40")


@pytest.mark.parametrize("name", ["0W-20", "5W-30", "10W-40", "15W-40"])
def test_each_oils_walther_line_stands_above_its_high_shear_viscosity(name):
    o = oils.oil(name)
    mu_150_mpas = o.viscosity(150.0) * 1e3
    assert mu_150_mpas >= o.hths_150c_mpas
    if name in WITHIN_15_PERCENT:
        assert mu_150_mpas <= 1.15 * o.hths_150c_mpas


def test_catalogue_entries_sit_in_their_sae_j300_grade():
    for name, o in oils.CATALOGUE.items():
        lo, hi = oils.J300_KV100[name.split("-")[1]]
        assert lo <= o.kv100_mm2s < hi, name
        assert o.source


@pytest.mark.parametrize(
    "kw, word",
    [
        (dict(kv40_mm2s=11.0, kv100_mm2s=60.0, density_15c_kg_m3=850.0), "falls with temperature"),
        (dict(kv40_mm2s=60.0, kv100_mm2s=60.0, density_15c_kg_m3=850.0), "falls with temperature"),
        (dict(kv40_mm2s=-1.0, kv100_mm2s=10.0, density_15c_kg_m3=850.0), "kv40_mm2s"),
        (dict(kv40_mm2s=60.0, kv100_mm2s=11.0, density_15c_kg_m3=85.0), "density_15c_kg_m3"),
        (dict(kv40_mm2s=60.0, kv100_mm2s=11.0, density_15c_kg_m3=850.0, pour_point_c=50.0), "pour_point_c"),
    ],
)
def test_unphysical_oils_are_refused(kw, word):
    with pytest.raises(params.ParameterError, match=word):
        oils.oil(kw)


def test_temperatures_outside_the_oil_are_refused():
    o = oils.oil("5W-30")
    with pytest.raises(params.ParameterError, match=r"allowed >= -35"):
        o.viscosity(-40.0)
    with pytest.raises(params.ParameterError, match=r"<= 200"):
        o.viscosity(250.0)
    with pytest.raises(params.ParameterError, match="not in the catalogue"):
        oils.oil("20W-50")
    with pytest.raises(params.ParameterError, match="unknown key"):
        oils.oil({"kv40": 60.0})
    with pytest.raises(params.ParameterError, match="supply_temperature_c"):
        thermal.ThermalModel("5W-30", -50.0)
    with pytest.raises(params.ParameterError, match="need the oil"):
        load_case("point_mass", ["h_ring_w_m2k=500"])
    with pytest.raises(params.ParameterError, match="needs oil_supply_temperature_c"):
        load_case("point_mass", ['oil="5W-30"'])
    with pytest.raises(params.ParameterError, match="needs oil_supply_temperature_c"):
        load_case("turbocharger", ['oil="5W-30"'])


# ---------------------------------------------------------------------------- flows


def test_side_leakage_is_the_circumferential_flow_difference(case):
    """A steady journal turning at w in a fixed bearing: the short film's side leakage from its edge flow,
    2 R L C V with V = eps w / 2, equals the classical continuity result (U L / 2)(h_max - h_min)
    = eps w R C L (the Couette flow entering at the widest gap minus that leaving at the narrowest)."""
    from frbfast.film import dispatch, packing

    fi, _ = packing.frb_films(case.frb.geometry, params.FilmOptions(), method="exact")
    C, L, R = fi[dispatch.P_C], fi[dispatch.P_L], fi[dispatch.P_R]
    eps, w = 0.6, 2000.0
    V = eps * abs(dispatch.wedge_speed(w, 0.0, dispatch.WEDGE_MEAN))
    q_side, q_p = thermal.film_flows(fi, eps, V, 0.0)
    U = w * R
    assert q_side == pytest.approx(0.5 * U * L * (2 * eps * C), rel=1e-14)
    assert q_p == 0.0
    # the supply-pressure flow: two axial Poiseuille flows from a feed at mid-length, 2 pi R C^3 dp / (12 mu L/2)
    # each in a centred film, and (1 + 1.5 eps^2) times that when eccentric
    mu = fi[dispatch.P_MU]
    q0 = thermal.film_flows(fi, 0.0, 0.0, 3e5)[1]
    assert q0 == pytest.approx(2 * (2 * math.pi * R * C**3 * 3e5 / (12 * mu * L / 2)), rel=1e-14)
    assert thermal.film_flows(fi, 0.5, 0.0, 3e5)[1] == pytest.approx(q0 * 1.375, rel=1e-14)


# ------------------------------------------------------------------------ steady states


def test_energy_balance_closes_at_a_steady_state(case, th):
    """Dissipated power = heat carried off by the supply oil + heat conducted to shaft and housing, each
    part recomputed here from the reported temperatures, flows, areas and coefficients; the powers
    are the film torques' at the reported viscosities (solved again independently)."""
    r = thermal.steady_state(case, 120000.0, thermal=th)
    g = case.frb.geometry
    eq = equilibrium.solve(case.with_options(geometry=replace(g, mu_inner=r.mu_inner_pa_s, mu_outer=r.mu_outer_pa_s)), 120000.0)
    assert eq.power_loss_inner_w == pytest.approx(r.power_loss_inner_w, rel=1e-8)
    assert eq.power_loss_outer_w == pytest.approx(r.power_loss_outer_w, rel=1e-8)
    o, ts = th.oil, th.oil_supply_temperature_c
    carried = o.cp_j_kgk * (
        o.density_at(r.temperature_inner_c) * r.flow_inner_m3_s * (r.temperature_inner_outlet_c - ts)
        + o.density_at(r.temperature_outer_c) * r.flow_outer_m3_s * (r.temperature_outer_outlet_c - ts)
    )
    h = thermal.H_DEFAULT
    to_shaft = h * 2 * math.pi * g.R_shaft * g.L_inner * (r.temperature_inner_c - ts)
    to_housing = h * 2 * math.pi * g.R_bore * g.L_outer * (r.temperature_outer_c - ts)
    dissipated = eq.power_loss_inner_w + eq.power_loss_outer_w
    assert carried + to_shaft + to_housing == pytest.approx(dissipated, rel=1e-8)
    # the ring passes on what it takes from the inner film to the outer one
    into_ring = h * 2 * math.pi * g.R_ring_inner * g.L_inner * (r.temperature_inner_c - r.temperature_ring_c)
    out_of_ring = h * 2 * math.pi * g.R_ring_outer * g.L_outer * (r.temperature_ring_c - r.temperature_outer_c)
    assert into_ring == pytest.approx(out_of_ring, rel=1e-8)
    assert abs(r.energy_balance_residual_w) < 1e-8 * dissipated
    # each film's viscosity is the oil's at its mean temperature, the mean of inlet (supply) and outlet
    assert r.mu_inner_pa_s == pytest.approx(o.viscosity(r.temperature_inner_c), rel=1e-14)
    assert r.temperature_inner_c == pytest.approx(0.5 * (ts + r.temperature_inner_outlet_c), abs=1e-12)


@pytest.mark.parametrize(
    "limit", [dict(oil_supply_pressure_pa=1e13), dict(h_shaft_w_m2k=1e12, h_ring_w_m2k=1e12, h_housing_w_m2k=1e12)]
)
def test_isothermal_limit(case, limit):
    """With (nearly) unlimited oil flow, or heat transfer to surfaces held at the supply temperature,
    the films stay at the supply temperature and the operating point is the isothermal one."""
    th = thermal.ThermalModel("5W-30", 90.0, **limit)
    r = thermal.steady_state(case, 150000.0, thermal=th)
    for t in (r.temperature_inner_c, r.temperature_outer_c, r.temperature_ring_c):
        assert abs(t - 90.0) < 1e-3
    iso = equilibrium.solve(_isothermal(case, th.oil.viscosity(90.0)), 150000.0)
    assert r.ring_speed_ratio == pytest.approx(iso.ring_speed_ratio, rel=1e-5)
    assert r.mechanics.eps_inner == pytest.approx(iso.eps_inner, rel=1e-4)


def test_ring_speed_ratio_falls_with_speed_where_the_isothermal_one_is_flat(case, th):
    """The bundled point-mass FRB with 5W-30 supplied at 90 C: the inner film runs hotter and thinner as
    the speed rises and drives the ring less (docs/frb-model.md section 11 compares the shape with the
    literature)."""
    rpm = np.linspace(20000.0, 200000.0, 7)
    pts = thermal.sweep(case, rpm, thermal=th)
    rsr = np.array([p.ring_speed_ratio for p in pts])
    iso_case = _isothermal(case, th.oil.viscosity(90.0))
    iso = np.array([equilibrium.solve(iso_case, x).ring_speed_ratio for x in rpm])
    assert np.all(np.diff(rsr) < 0)
    assert rsr[-1] < 0.6 * rsr[0]
    assert np.ptp(iso) < 0.01 * iso.mean()
    t_in = np.array([p.temperature_inner_c for p in pts])
    t_out = np.array([p.temperature_outer_c for p in pts])
    assert np.all(np.diff(t_in) > 0) and np.all(t_in > t_out)


def test_tolerance_and_determinism(case, th):
    a = thermal.steady_state(case, 80000.0, thermal=th)
    b = thermal.steady_state(case, 80000.0, xtol_c=1e-6, thermal=th)
    c = thermal.steady_state(case, 80000.0, thermal=th)
    assert abs(a.temperature_inner_c - b.temperature_inner_c) < 1e-5
    assert a.as_dict() == c.as_dict()


def test_thermal_growth_moves_the_clearances_by_the_expansions(case):
    th = thermal.ThermalModel("5W-30", 90.0, thermal_growth=True)
    g = case.frb.geometry
    ci, co = thermal.clearances(case, th, 110.0)
    assert ci == pytest.approx(g.C_inner + 18e-6 * g.R_ring_inner * 90.0 - 11.5e-6 * g.R_shaft * 70.0, rel=1e-14)
    assert co == pytest.approx(g.C_outer + 10.5e-6 * g.R_bore * 70.0 - 18e-6 * g.R_ring_outer * 90.0, rel=1e-14)
    r = thermal.steady_state(case, 100000.0, thermal=th)
    assert r.C_inner_m > g.C_inner and r.C_outer_m < g.C_outer  # a ring hotter than shaft and housing
    hot = thermal.ThermalModel("5W-30", 90.0, thermal_growth=True, alpha_ring_per_k=1e-4, housing_temperature_c=-30.0)
    with pytest.raises(params.ParameterError, match="closes the C_outer clearance"):
        thermal.clearances(case, hot, 200.0)


# ------------------------------------------------------------------------------------- CLI


def test_cli_sweep_writes_json_and_figure(tmp_path, capsys):
    out = tmp_path / "th"
    rc = cli_main(
        [
            "equilibrium",
            "point_mass",
            "--rpm",
            "20000",
            "--rpm-max",
            "60000",
            "--points",
            "3",
            "--set",
            'oil="5W-30"',
            "--set",
            "oil_supply_temperature_c=90",
            "--out",
            str(out),
        ]
    )
    assert rc == 0
    import json

    doc = json.loads((out / "thermal.json").read_text())
    assert [p["shaft_speed_rpm"] for p in doc["points"]] == [20000.0, 40000.0, 60000.0]
    assert doc["thermal"]["oil"]["source"]
    assert (out / "thermal.png").stat().st_size > 10000
    assert "RSR iso" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, word",
    [
        (["--set", 'oil="20W-50"', "--set", "oil_supply_temperature_c=90"], "not in the catalogue"),
        (["--set", "oil={kv40_mm2s=60.0,kv100_mm2s=11.0}", "--set", "oil_supply_temperature_c=90"], "missing"),
        (["--set", 'oil="5W-30"'], "oil_supply_temperature_c"),
        (["--set", 'oil="5W-30"', "--set", "oil_supply_temperature_c=-60"], "allowed >= -35"),
        (["--rpm-max", "9e4"], "--rpm-max"),
        (["--set", 'oil="5W-30"', "--set", "oil_supply_temperature_c=90", "--out", "x"], "only a sweep"),
    ],
)
def test_cli_bad_thermal_input_is_said_plainly(argv, word, capsys):
    rc = cli_main(["equilibrium", "point_mass", "--rpm", "50000", *argv])
    err = capsys.readouterr().err
    assert rc == 2 and word in err and "Traceback" not in err


def test_case_keys_round_trip_with_an_oil():
    from frbfast.cases import build, case_keys

    for oil in ('"5W-30"', "{kv40_mm2s=68.0,kv100_mm2s=10.5,density_15c_kg_m3=860.0}"):
        c = load_case("point_mass", [f"oil={oil}", "oil_supply_temperature_c=80", "thermal_growth=true"])
        assert build(c.name, case_keys(c)) == c
        assert c.frb.geometry.mu_inner == c.frb.thermal.oil.viscosity(80.0)
    with pytest.raises(params.ParameterError, match="thermal.steady_state"):
        equilibrium.solve(c, 50000.0)


def test_linear_coefficients_of_thermal_films_are_those_at_their_steady_temperatures():
    """frbfast campbell with an oil: each FRB is linearised at its steady thermal state, i.e. exactly as the
    isothermal FRB with the oil's viscosities at those temperatures (its twin, built here)."""
    from dataclasses import replace as dc_replace
    from frbfast import linear
    from frbfast.models import rotor_case

    case = rotor_case.build(load_case("turbocharger", OIL_KEYS))
    rpm = 150000.0
    eq, dL = linear.frb_jacobian(case, rpm, 0)
    c = case.frbs[0]
    pm_case = linear.point_mass_case(case, 0)  # the FRB carrying its journal's static load
    ss = thermal.steady_state(pm_case, rpm)
    assert ss.temperature_inner_c > 100.0 and eq.ring_speed_ratio == ss.ring_speed_ratio
    twin_frb = dc_replace(c, geometry=dc_replace(c.geometry, mu_inner=ss.mu_inner_pa_s, mu_outer=ss.mu_outer_pa_s), thermal=None)
    twin = dc_replace(case, frbs=(twin_frb,) + tuple(dc_replace(f, thermal=None) for f in case.frbs[1:]))
    eq2, dL2 = linear.frb_jacobian(twin, rpm, 0)
    assert eq2.ring_speed_ratio == pytest.approx(ss.ring_speed_ratio, rel=1e-8)
    assert np.allclose(dL, dL2, rtol=1e-6, atol=1e-9 * np.abs(dL).max())
    iso = linear.frb_jacobian(rotor_case.build(load_case("turbocharger")), rpm, 0)[1]
    assert not np.allclose(dL, iso, rtol=1e-2)  # the hot films are another bearing


def test_a_rotor_frb_entry_has_its_own_surroundings():
    """Under a shared oil, each FRB of a rotor case may have its own shaft and housing temperatures and heat
    transfer (the turbine side's hotter shaft); without an oil those keys are refused by name."""
    from frbfast.models import rotor_case

    frbs = [{"name": "compressor side", "z": 0.036}, {"name": "turbine side", "z": 0.064, "shaft_temperature_c": 150.0}]
    spec = load_case("turbocharger", {"oil": "5W-30", "oil_supply_temperature_c": 90.0, "frbs": frbs})
    case = rotor_case.build(spec)
    assert case.frbs[0].thermal.t_shaft_c == 90.0 and case.frbs[1].thermal.t_shaft_c == 150.0
    hot = [thermal.steady_state(linear.point_mass_case(case, k), 150000.0).temperature_inner_c for k in range(2)]
    assert hot[1] > hot[0] + 1.0
    with pytest.raises(params.ParameterError, match="need the oil"):
        load_case("turbocharger", {"frbs": frbs})
