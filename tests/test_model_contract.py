"""Every model against the written contract (frbfast.models.contract): its record's fields, its compiled
functions' signatures and consistency (the Jacobian against central differences of the right-hand side,
the fused right-hand side against the plain one, the monitor's margins against the state), and the
registry's round trip of its case through a store's record."""

import math

import numpy as np
import pytest

from frbfast.cases import from_toml, load_case
from frbfast.film import dispatch
from frbfast.models import contract, registry
from frbfast.results import load_table

THERMAL = ["oil=5W-30", "oil_supply_temperature_c=90"]
# a case that runs each model (and each kind of case's record)
CASES = {
    "point_mass": ("point_mass", []),
    "point_mass_thermal": ("point_mass", THERMAL),
    "point_mass, locked ring": ("semi_floating_point_mass", []),
    "rotor_frb": ("turbocharger", []),
    "rotor_frb_thermal": ("turbocharger", THERMAL),
    "rotor_frb, finite-element spec": ("demonstrator", []),
}
T = 1.0  # s: 25,000 RPM on every bundled run-up's profile


def _state(model):
    """A state off centre: each journal at 0.3 of its inner clearance, each ring at 0.2 of its outer one,
    moving, a floating ring spinning; temperatures 5 K above the supply."""
    case = model.case
    frbs = case.frbs
    y = np.zeros(len(model.state_names))
    for k, c in enumerate(frbs):
        L = case.layout_of(k) if len(frbs) > 1 else model.layout
        g = c.geometry
        y[L[2]], y[L[3]] = 0.2 * g.C_outer, 0.05 * g.C_outer
        y[L[0]], y[L[1]] = y[L[2]] + 0.3 * g.C_inner, y[L[3]] - 0.1 * g.C_inner
        y[L[4]], y[L[5]], y[L[6]], y[L[7]] = 1e-3, -2e-3, 5e-4, 1e-3
        y[L[8]] = 0.0 if c.ring.locked else 400.0
    for i, name in enumerate(model.state_names):
        if name.startswith("dT_"):
            y[i] = 5.0
    return y


@pytest.fixture(scope="module", params=list(CASES), ids=list(CASES))
def built(request):
    name, sets = CASES[request.param]
    model = registry.model_for(load_case(name, sets or None))
    p = model.pack_params()
    tab = load_table(model.case, model.case.run.film)
    return request.param, model, p, tab


def test_the_record_names_and_sizes_every_state(built):
    label, m, p, tab = built
    assert isinstance(m, contract.Model) and m.name in registry.MODELS
    n = len(m.state_names)
    assert len(set(m.state_names)) == n and m.state_atol.shape == (n,) and np.all(m.state_atol > 0)
    assert len(m.layout) == len(contract.FRB_STATES) and all(0 <= i < n for i in m.layout)
    assert m.kinematic_simplified <= m.kinematic_full < n and 0 <= m.slow_states < n
    assert m.n_frbs == len(m.case.frbs)
    assert m.thermal == (m.thermal_along is not None) == m.name.endswith("_thermal")
    prof = m.speed_profile(p)
    assert prof.shape[0] == 3 and np.all(np.diff(prof[0]) > 0)
    if m.name.startswith("point_mass"):  # its states are FRB_STATES in order, by name
        assert m.state_names[:9] == contract.FRB_STATES and m.layout == tuple(range(9))


def test_the_jacobian_is_the_derivative_of_the_right_hand_side(built):
    label, m, p, tab = built
    y = _state(m)
    n = y.size
    work = np.empty(m.n_work)
    f = np.empty(n)
    m.rhs(T, y, p, tab, work, f)
    assert np.all(np.isfinite(f))
    J, f0 = np.empty((n, n)), np.full(n, np.nan)
    steps = 1e-7 * np.maximum(np.abs(y), 1e-6)
    m.jac(T, y, f0, steps, p, tab, work, J)
    if m.jac_writes_rhs:
        assert np.allclose(f0, f, rtol=1e-9, atol=1e-12 * np.abs(f).max())
    fd = np.empty((n, n))
    fp, fm = np.empty(n), np.empty(n)
    for j in range(n):
        h = 1e-6 * max(abs(y[j]), 1e-6 if j not in m.layout[:4] else 1e-9)
        yp, ym = y.copy(), y.copy()
        yp[j] += h
        ym[j] -= h
        m.rhs(T, yp, p, tab, work, fp)
        m.rhs(T, ym, p, tab, work, fm)
        fd[:, j] = (fp - fm) / (yp[j] - ym[j])
    scale = np.abs(fd).max(axis=1, keepdims=True) + 1e-300
    err = np.abs(J - fd) / scale
    slow = [i for i, name in enumerate(m.state_names) if name.startswith("dT_")]  # the temperatures
    mech = [i for i in range(n) if i not in slow]
    assert np.max(err[mech]) < 2e-3, label
    if slow:  # their rows: the derivative in the temperatures (the contract lets them leave out
        assert np.max(err[np.ix_(slow, slow)]) < 2e-3, label  # the flows' dependence on the motion)
    for i in range(m.kinematic_full):  # the kinematic rows are exact
        assert J[i].sum() == 1.0 and np.count_nonzero(J[i]) == 1


def test_the_monitor_writes_each_films_margin_first(built):
    label, m, p, tab = built
    y = _state(m)
    out = np.full(m.n_margin(p) + 4 * m.n_frbs, np.nan)
    m.monitor(T, y, p, tab, np.empty(m.n_work), out)
    case = m.case
    frbs = case.frbs
    for k, c in enumerate(frbs):
        L = case.layout_of(k) if len(frbs) > 1 else m.layout
        eps_i = math.hypot(y[L[0]] - y[L[2]], y[L[1]] - y[L[3]]) / c.geometry.C_inner
        eps_o = math.hypot(y[L[2]], y[L[3]]) / c.geometry.C_outer
        margins = out[2 * k : 2 * k + 2]
        if not m.thermal:  # thermal films' clearances grow with their temperatures
            assert margins == pytest.approx([1 - eps_i, 1 - eps_o], rel=1e-12)
        else:
            assert np.all((margins > 0) & (margins < 1))
    assert np.all(np.isfinite(out[: m.n_margin(p)]))


def test_the_film_outputs_follow_a_trajectory(built):
    label, m, p, tab = built
    y = np.array([_state(m), _state(m)])
    t = np.array([T, T + 1e-3])
    for k in range(m.n_frbs):
        films, ws = m.film_outputs_along(t, y, p, tab, k)
        assert films.shape == (2, 2, dispatch.N_OUT) and ws.shape == (2,) and np.all(ws > 0)
        assert np.all(films[:, :, dispatch.O_EPS] > 0) and np.all(films[:, :, dispatch.O_EPS] < 1)


def test_the_registry_restores_the_case_from_its_record(built):
    label, m, p, tab = built
    rec = registry.case_record(m.case)
    back = registry.case_from_record(rec["case_kind"], from_toml(m.case.name, rec["case_toml"]))
    again = registry.model_for(back)
    assert again.name == m.name and again.state_names == m.state_names
    assert np.array_equal(again.pack_params(), p)  # the same packed parameters: the same fingerprint
