"""Sealed ends of the outer film (a sealed squeeze-film damper, docs/frb-model.md section 10): the closed forms
of a centred circular orbit, the independent quadrature of p(theta, z), the open-ends limit, the rectangle
rule's convergence, what a case refuses, and a run-up."""

import math
import re

import numpy as np
import pytest

import frbfast.runup as ru
from frbfast import film
from frbfast.cases import load_case
from frbfast.params import ParameterError

C, L, R, MU = 50e-6, 7e-3, 5.5e-3, 12e-3  # the thesis FRB's outer film
FILM = dict(clearance=C, length=L, radius=R, viscosity=MU)
KAPPA_1 = C**3 / (3 * MU * L)  # the leakage at which the seal's pressure equals the film's (kappa 1)
WHIRL = 300.0  # rad/s


def _orbit(eps):
    """A centred circular orbit of amplitude eps C and whirl speed WHIRL, at its point on +x (a pure squeeze)."""
    e = eps * C
    return dict(dx=e, dy=0.0, vx=0.0, vy=e * WHIRL)


@pytest.mark.parametrize("eps", [0.1, 0.3, 0.5, 0.7, 0.9])
@pytest.mark.parametrize("kappa", [0.2, 1.0, 5.0])
def test_centred_orbit_forces_are_the_open_damper_and_the_seal_in_closed_form(eps, kappa):
    """Full film: F_r = 0, F_t = -pi mu R L^3 eps w / (C^2 (1 - eps^2)^1.5) - pi e w L^2 R / (2 c_s); half film
    (the thesis's rule, dp_c = 0): F_r = -2 mu R L^3 eps^2 w / (C^2 (1 - eps^2)^2) (the seal's pressure, odd about
    the line of centres, adds none) and half the full film's F_t."""
    cs = KAPPA_1 / kappa
    e = eps * C
    ft_open = -math.pi * MU * R * L**3 * eps * WHIRL / (C**2 * (1 - eps**2) ** 1.5)
    ft_seal = -math.pi * e * WHIRL * L**2 * R / (2 * cs)
    fr_half = -2 * MU * R * L**3 * eps**2 * WHIRL / (C**2 * (1 - eps**2) ** 2)
    full = film.evaluate(**FILM, **_orbit(eps), edge_pressure=1e12, cavitation_margin=1e12, seal_leakage=cs)
    half = film.evaluate(**FILM, **_orbit(eps), edge_pressure=film.ATM, cavitation_margin=0.0, seal_leakage=cs)
    scale = abs(ft_open + ft_seal)
    assert abs(full.fx) < 1e-12 * scale and full.fy == pytest.approx(ft_open + ft_seal, rel=1e-12)
    assert half.fx == pytest.approx(fr_half, rel=1e-12) and half.fy == pytest.approx(0.5 * (ft_open + ft_seal), rel=1e-12)
    rect = film.evaluate(
        **FILM, **_orbit(eps), edge_pressure=1e12, cavitation_margin=1e12, seal_leakage=cs, method="rectangle", n_points=400
    )
    assert rect.fy == pytest.approx(full.fy, rel=1e-9)  # a trigonometric polynomial: the rule is exact


STATES = [  # (eps, attitude, |v| m/s, its direction, w_inner rad/s, kappa): partly cavitated films
    (0.3, 0.4, 0.05, 2.0, 800.0, 1.0),
    (0.6, 2.5, 0.2, -1.0, 0.0, 0.3),
    (0.8, -1.2, 0.02, 0.7, 2500.0, 3.0),
    (0.5, 1.0, 0.4, 2.9, 0.0, 10.0),
]


@pytest.mark.parametrize("state", STATES, ids=[f"eps {s[0]}, kappa {s[5]}" for s in STATES])
def test_the_sealed_film_matches_quadrature_of_its_pressure_field(state):
    """The module's integrals against scipy's adaptive quadrature of the clipped field p(theta, z) with the seal's
    pressure in it (frbfast.film.quadrature, no dimensionless weights): forces, torques, drag and the peak."""
    eps, att, v, va, w, kappa = state
    st = dict(dx=eps * C * math.cos(att), dy=eps * C * math.sin(att), vx=v * math.cos(va), vy=v * math.sin(va), w_inner=w)
    a = film.evaluate(**FILM, **st, seal_leakage=KAPPA_1 / kappa)
    b = film.evaluate(**FILM, **st, seal_leakage=KAPPA_1 / kappa, method="quadrature")
    assert 0.0 < a.lam < 1e3  # a cavitation margin that matters
    force = math.hypot(b.fx, b.fy)
    for x, y, s in (
        (a.fx, b.fx, force),
        (a.fy, b.fy, force),
        (a.drag_x, b.drag_x, math.hypot(b.drag_x, b.drag_y)),
        (a.torque_inner, b.torque_inner, abs(b.torque_inner)),
        (a.peak_pressure, b.peak_pressure, b.peak_pressure),
    ):
        assert abs(x - y) <= 1e-9 * s
    open_ = film.evaluate(**FILM, **st)
    assert math.hypot(a.fx, a.fy) > math.hypot(open_.fx, open_.fy)  # the seal holds the oil in: more force


def test_a_leaky_seal_tends_to_open_ends_linearly():
    """c_s -> infinity is the open damper: the difference falls as 1 / c_s (first order), the sealed values
    tend to the open ones."""
    st = dict(dx=0.5 * C, dy=0.1 * C, vx=0.03, vy=0.1, w_inner=500.0)
    o = film.evaluate(**FILM, **st)
    d = [abs(film.evaluate(**FILM, **st, seal_leakage=KAPPA_1 * k).fy - o.fy) for k in (1e2, 1e3, 1e4)]
    assert d[0] / d[1] == pytest.approx(10.0, rel=0.05) and d[1] / d[2] == pytest.approx(10.0, rel=0.01)
    assert d[2] < 1e-3 * abs(o.fy)


def test_the_rectangle_rule_converges_to_the_sealed_film():
    st = dict(dx=0.6 * C, dy=0.0, vx=0.02, vy=0.15, w_inner=0.0)
    ref = film.evaluate(**FILM, **st, seal_leakage=KAPPA_1)
    errs = [
        abs(film.evaluate(**FILM, **st, seal_leakage=KAPPA_1, method="rectangle", n_points=n).fy - ref.fy) / abs(ref.fy)
        for n in (100, 400, 1600)
    ]
    assert errs[0] > errs[1] > errs[2] and errs[2] < 1e-5


@pytest.mark.parametrize(
    "keys,said",
    [
        ({"outer_seal_leakage": 1e-10, "film": "table"}, "the film tables carry open ends only"),
        ({"outer_seal_leakage": 1e-10, "film_model": "finite", "film": "table"}, "sealed ends are a short film's"),
        ({"outer_seal_leakage": -1.0}, "outer_seal_leakage = -1.0 m^2/(Pa s): allowed > 0"),
        ({"outer_seal_leakage": 1e-10, "oil": "5W-30", "oil_supply_temperature_c": 90.0}, "thermal films"),
    ],
)
def test_what_a_sealed_case_refuses_is_named(keys, said):
    with pytest.raises(ParameterError, match=re.escape(said)):
        load_case("semi_floating_point_mass", keys)


def test_a_sealed_damper_runs_up_and_its_record_names_it(tmp_path):
    case = load_case("semi_floating_point_mass", {"outer_seal_leakage": KAPPA_1, "shaft_speed_rpm": 30000.0})
    assert case.run.film == "exact"  # the default where the tables cannot serve
    r = ru.runup(case, t_end=0.02, out=tmp_path / "s", progress=False)
    assert r.status == "complete" and np.all(r.state("w_r") == 0.0)
    assert r.meta["formulation"]["outer_ends"] == "sealed"
    assert r.meta["formulation"]["outer_seal_leakage_m2_per_pa_s"] == KAPPA_1
    from frbfast.analysis.summary import analyse
    from frbfast.analysis.summary_text import format_summary

    s = analyse(r).summary
    assert s["outer_ends"] == "sealed" and "semi-floating ring bearing, sealed outer-film ends" in format_summary(s)
    back = ru.load(tmp_path / "s")
    assert back.case == case and np.array_equal(back.y, r.y)
    with pytest.raises(ParameterError, match="the film tables carry open ends only"):
        ru.runup(case, film="table", t_end=0.02, out=tmp_path / "t", progress=False)
