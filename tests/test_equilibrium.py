"""Steady operating point: force and torque balance, and agreement with a settled time integration."""

import math

import numpy as np
import pytest

import frbfast.runup as ru
from frbfast import equilibrium
from frbfast.cases import load_case

G = 9.81


@pytest.fixture(scope="module", params=[101325.0, 0.0], ids=["margin", "literal_thesis"])
def verification(request):
    case = load_case("verification", {"cavitation_margin": request.param, "film": "exact"})
    return case, equilibrium.solve(case, 120.0)


def test_films_carry_the_weights(verification):
    case, eq = verification
    assert math.isclose(eq.load_inner_n, 0.2 * G, rel_tol=1e-6)
    assert math.isclose(eq.load_outer_n, 0.3 * G, rel_tol=1e-6)
    assert abs(eq.torque_ring_inner_film_nm + eq.torque_ring_outer_film_nm) < 1e-9 * abs(eq.torque_ring_inner_film_nm)
    assert 0 < eq.eps_inner < 1 and 0 < eq.eps_outer < 1
    assert 0 < eq.ring_speed_ratio < 0.5
    # steady state: all the shaft's power is dissipated in the two films
    assert math.isclose(eq.power_loss_w, -eq.torque_shaft_nm * 120.0 * 2 * math.pi / 60, rel_tol=1e-9)
    assert eq.formulation["wedge"] == "thesis"


def test_time_integration_settles_to_equilibrium(verification, tmp_path):
    """A run at constant speed (frbfast's Radau, exact films, rtol 1e-9) settles to the solution of
    the steady force and torque balance. (scipy's BDF at rtol 1e-9, atol 1e-14 was used here before:
    near t = 5.7 s it creeps at steps of 1e-7 s, where the accelerations are at the rounding level
    of the film forces, and whether it got through depended on the last bits of the right-hand side.)"""
    case, eq = verification
    tight = case.with_options(rtol=1e-9, atol=1e-14)
    r = ru.runup(tight, t_end=12.0, dt=0.01, out=tmp_path / "settle", progress=False)
    assert r.status == "complete"
    y = r.y[-1]
    ref = eq.state()
    assert np.max(np.abs(y[:4] - ref[:4])) < 1e-6 * 36e-6
    assert math.isclose(y[8], ref[8], rel_tol=1e-6)
    assert np.max(np.abs(y[4:8])) < 1e-9


def test_point_mass_equilibrium_across_speeds():
    case = load_case("point_mass", {"film": "exact"})
    prev = None
    for rpm in (5000.0, 30000.0, 120000.0):
        eq = equilibrium.solve(case, rpm)
        assert math.isclose(eq.load_inner_n, 35e-3 * G, rel_tol=1e-6)
        assert math.isclose(eq.load_outer_n, (35e-3 + 3.47e-3) * G, rel_tol=1e-6)
        if prev is not None:
            assert eq.eps_inner < prev.eps_inner  # faster shaft, stiffer film
            assert eq.power_loss_w > prev.power_loss_w
        prev = eq
