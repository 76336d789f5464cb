"""Steady operating point: force and torque balance, and agreement with a settled time integration."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from frbfast import equilibrium
from frbfast.cases import load_case
from frbfast.film import kernel as fk
from frbfast.models import point_mass as pm

G = 9.81


@pytest.fixture(scope="module", params=["margin", "literal_thesis"])
def verification(request):
    case = load_case("verification", {"cavitation": request.param, "film": "exact"})
    return case, equilibrium.solve(case, 120.0)


def test_films_carry_the_weights(verification):
    case, eq = verification
    assert math.isclose(eq.force_inner_n, 0.2 * G, rel_tol=1e-6)
    assert math.isclose(eq.force_outer_n, 0.3 * G, rel_tol=1e-6)
    assert abs(eq.torque_ring_inner_film_nm + eq.torque_ring_outer_film_nm) < 1e-9 * abs(eq.torque_ring_inner_film_nm)
    assert 0 < eq.eps_inner < 1 and 0 < eq.eps_outer < 1
    assert 0 < eq.ring_speed_ratio < 0.5
    # steady state: all the shaft's power is dissipated in the two films
    assert math.isclose(eq.power_loss_w, -eq.torque_shaft_nm * 120.0 * 2 * math.pi / 60, rel_tol=1e-9)
    assert eq.formulation["wedge"] == "thesis"


def test_time_integration_settles_to_equilibrium(verification):
    case, eq = verification
    mp, fi, fo, prof = pm.pack(case)
    dy = np.empty(pm.N_STATE)
    work = np.empty(pm.N_WORK)

    def f(t, y):
        pm.rhs(t, y, mp, fi, fo, prof, fk.NO_TABLE, fk.NO_TABLE, dy, work)
        return dy.copy()

    sol = solve_ivp(f, (0.0, 12.0), np.zeros(pm.N_STATE), method="BDF", rtol=1e-9, atol=1e-14)
    assert sol.status == 0
    y = sol.y[:, -1]
    ref = eq.state()
    assert np.max(np.abs(y[:4] - ref[:4])) < 1e-6 * 36e-6
    assert math.isclose(y[8], ref[8], rel_tol=1e-6)
    assert np.max(np.abs(y[4:8])) < 1e-9


def test_point_mass_equilibrium_across_speeds():
    case = load_case("point_mass", {"film": "exact"})
    prev = None
    for rpm in (5000.0, 30000.0, 120000.0):
        eq = equilibrium.solve(case, rpm)
        assert math.isclose(eq.force_inner_n, 35e-3 * G, rel_tol=1e-6)
        assert math.isclose(eq.force_outer_n, (35e-3 + 3.47e-3) * G, rel_tol=1e-6)
        if prev is not None:
            assert eq.eps_inner < prev.eps_inner          # faster shaft, stiffer film
            assert eq.power_loss_w > prev.power_loss_w
        prev = eq
