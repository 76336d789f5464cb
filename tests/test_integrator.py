"""The compiled Radau IIA integrator on standard stiff problems, against scipy and theory."""

import functools
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from frbfast.integrate import common
from frbfast.integrate import radau as R
from frbfast.integrate import radau_constants as RC
from frbfast.integrate import radau_linalg as RL
from frbfast.integrate import radau_newton as RN
from stiff_problems import heated_oscillator, linear_oscillator, no_jac, no_monitor, robertson, van_der_pol, van_der_pol_jac


def _run(
    fun,
    y0,
    t_end,
    p,
    rtol,
    atol,
    dt_out,
    h0=0.0,
    h_max=1e300,
    jac=None,
    newton=R.NEWTON_SIMPLIFIED,
    n_kin=0,
    n_slow=0,
    newton_tol=0.0,
):
    y = np.array(y0, float)
    st = R.new_state(0.0, h0)
    stats = R.new_stats()
    m = int(round(t_end / dt_out)) + 2 if dt_out > 0 else 1
    oy, ot = np.empty((m, y.size)), np.empty(m)
    flags, opts = R.settings(
        rtol,
        dt_out,
        h_min=1e-14,
        h_max=h_max,
        use_jac=0 if jac is None else 1,
        newton=newton,
        n_kin=n_kin,
        max_steps=10**7,
        n_slow=n_slow,
        newton_tol=newton_tol,
    )
    nw = R.radau_chunk(
        fun,
        jac or no_jac,
        no_monitor,
        flags,
        opts,
        st,
        y,
        t_end,
        np.array(p, float),
        np.zeros(1),
        np.zeros(1),
        np.full(y.size, atol),
        0,
        oy,
        ot,
        *R.no_step_record(y.size),
        stats,
    )
    assert stats[common.S_STATUS] == common.ST_DONE
    return y, stats, ot[:nw], oy[:nw]


def test_method_constants():
    """TI A^-1 T is block diagonal: the real eigenvalue and the complex pair of A^-1."""
    L = RC.TI @ RC.A_INV @ RC.T
    assert np.allclose(
        L,
        [[RC.MU_REAL, 0, 0], [0, RC.MU_COMPLEX.real, RC.MU_COMPLEX.imag], [0, -RC.MU_COMPLEX.imag, RC.MU_COMPLEX.real]],
        atol=1e-12,
    )
    assert np.allclose(RC.C, [(4 - math.sqrt(6)) / 10, (4 + math.sqrt(6)) / 10, 1.0])
    # the embedded error weights: E (times z) annihilates the stage values of polynomials of degree <= 2
    assert np.allclose(RC.E, np.array([-13 - 7 * math.sqrt(6), -13 + 7 * math.sqrt(6), -1]) / 3)


def _problem(name):
    """(f, its Jacobian, t_end, y0) of a named stiff problem, as scipy takes them."""
    if name == "heated oscillator":  # stiff_problems.heated_oscillator with the parameters HEATED
        w, z, b, k, c = HEATED
        f = lambda t, y: [y[1], -w * w * y[0] - 2 * z * (1 + b * y[2]) * w * y[1], -k * y[2] + c * y[1] ** 2]
        jac = lambda t, y: [
            [0.0, 1.0, 0.0],
            [-w * w, -2 * z * (1 + b * y[2]) * w, -2 * z * b * w * y[1]],
            [0.0, 2 * c * y[1], -k],
        ]
        return f, jac, 5.0, [1.0, 0.0, 0.0]
    if name == "van der Pol":
        mu = 1000.0
        f = lambda t, y: [y[1], mu * (1 - y[0] ** 2) * y[1] - y[0]]
        jac = lambda t, y: [[0.0, 1.0], [-2.0 * mu * y[0] * y[1] - 1.0, mu * (1 - y[0] ** 2)]]
        return f, jac, 3000.0, [2.0, 0.0]
    f = lambda t, y: [-0.04 * y[0] + 1e4 * y[1] * y[2], 0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] ** 2, 3e7 * y[1] ** 2]
    jac = lambda t, y: [
        [-0.04, 1e4 * y[2], 1e4 * y[1]],
        [0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1]],
        [0.0, 6e7 * y[1], 0.0],
    ]
    return f, jac, 1e5, [1.0, 0.0, 0.0]


@functools.lru_cache(maxsize=None)
def _reference(name, atol):
    """The tight reference of a named problem by another method than ours: scipy's LSODA (ODEPACK's
    Adams/BDF) at rtol 1e-12 with the exact Jacobian, dense. At the tests' output times it agrees with
    scipy's Radau at the same tolerances to 2.5e-9 (van der Pol, |y0| up to 2), 1.4e-11 (Robertson) and
    1.9e-10 (the heated oscillator, |y2| up to 8.6), far inside the 1e-7 the tightest test resolves."""
    f, jac, t_end, y0 = _problem(name)
    return solve_ivp(f, (0, t_end), y0, method="LSODA", rtol=1e-12, atol=atol, jac=jac, dense_output=True)


@functools.lru_cache(maxsize=None)
def _scipy_radau(name, rtol, atol):
    """scipy's Radau on a named problem at the test's tolerance: its step count, solved once for every
    parametrisation that uses it."""
    f, _, t_end, y0 = _problem(name)
    return solve_ivp(f, (0, t_end), y0, method="Radau", rtol=rtol, atol=atol)


# (Newton iteration, kinematic rows eliminated): van der Pol's y0' = y1 is one kinematic row
NEWTONS = [(R.NEWTON_SIMPLIFIED, 0), (R.NEWTON_SIMPLIFIED, 1), (R.NEWTON_FULL, 0), (R.NEWTON_FULL, 1)]


@pytest.mark.parametrize("newton,n_kin", NEWTONS)
@pytest.mark.parametrize("rtol", [1e-5, 1e-7])
def test_van_der_pol_mu_1000_against_scipy(rtol, newton, n_kin):
    mu = 1000.0
    ref = _reference("van der Pol", 1e-12)
    y, stats, ot, oy = _run(van_der_pol, [2.0, 0.0], 3000.0, [mu], rtol, rtol, 30.0, newton=newton, n_kin=n_kin)
    yr = ref.sol(ot).T
    err = np.abs(oy - yr) / (rtol + rtol * np.abs(yr))
    assert err.max() < 2.0  # global error within what the tolerances promise
    ours = _scipy_radau("van der Pol", rtol, rtol)
    assert stats[common.S_ACCEPTED] < 2 * ours.t.size  # no more steps than scipy's Radau


@pytest.mark.parametrize("newton", [R.NEWTON_SIMPLIFIED, R.NEWTON_FULL])
@pytest.mark.parametrize("rtol", [1e-4, 1e-7])
def test_robertson_against_scipy(rtol, newton):
    ref = _reference("Robertson", 1e-16)
    atol = 1e-6 * rtol
    y, stats, ot, oy = _run(robertson, [1, 0, 0], 1e5, [0.0], rtol, atol, 1e3, newton=newton)
    yr = ref.sol(ot).T
    assert (np.abs(oy - yr) / (atol + rtol * np.abs(yr))).max() < 2.0
    assert abs(y.sum() - 1.0) < 1e-12  # conservation of y0 + y1 + y2


@pytest.mark.parametrize("newton,n_kin", NEWTONS)
def test_convergence_order_is_five(newton, n_kin):
    w, z = 2 * math.pi, 0.01
    wd = w * math.sqrt(1 - z * z)
    exact = math.exp(-z * w * 2.0) * (math.cos(wd * 2.0) + z * w / wd * math.sin(wd * 2.0))
    errs = []
    for h in (0.1, 0.05, 0.025, 0.0125):  # fixed steps: loose tolerance, step capped at h
        y, *_ = _run(linear_oscillator, [1.0, 0.0], 2.0, [w, z], 1e3, 1e3, 0.0, h0=h, h_max=h, newton=newton, n_kin=n_kin)
        errs.append(abs(y[0] - exact))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(np.abs(orders - 5.0) < 0.15), orders


HEATED = [2 * math.pi, 0.02, 2.0, 1e5, 5e4]  # w, z, b, k (stiff: 1e5 /s), c


@pytest.mark.parametrize("n_kin", [0, 1])
def test_slow_tail_states_against_scipy(n_kin):
    """Full Newton with the last state left out of its coupled system (n_slow = 1: corrected on its own
    diagonal, the others' corrections carried in) solves the same problem to the same accuracy as the
    coupled iteration, in about as many steps, though that state's own rate (1e5 /s) is far beyond 1 / h:
    the diagonal takes it. Errors against the tight reference (:func:`_reference`), scaled by atol = rtol = 1e-6
    (the quasi-steady tail state is the least accurate for both: measured 2.06 and 2.02)."""
    ref = _reference("heated oscillator", 1e-14)
    rtol = 1e-6
    errs, steps = [], []
    for n_slow in (0, 1):
        y, stats, ot, oy = _run(
            heated_oscillator, [1.0, 0.0, 0.0], 5.0, HEATED, rtol, rtol, 0.05, newton=R.NEWTON_FULL, n_kin=n_kin, n_slow=n_slow
        )
        yr = ref.sol(ot).T
        errs.append((np.abs(oy - yr) / (rtol + rtol * np.abs(yr))).max(axis=0))
        steps.append(stats[common.S_ACCEPTED])
    assert np.abs(yr[:, 2]).max() > 0.5  # the tail state matters: it doubles the damping and more
    coupled, slow = errs
    assert np.all(slow[:2] < 1.0) and slow[2] < 1.5 * coupled[2]
    assert steps[1] <= 1.2 * steps[0]


def test_slow_tail_keeps_the_order_five():
    """Fixed steps on the heated oscillator with a mild tail (k = 5 /s), the Newton iteration run to
    convergence (newton_tol 1e-13: the slow state's correction contracts linearly, so a loose iteration
    would leave its own error): n_slow = 1 converges at the method's order, as the coupled iteration."""
    p = [2 * math.pi, 0.02, 2.0, 5.0, 5.0]
    ref, *_ = _run(heated_oscillator, [1.0, 0.0, 0.0], 2.0, p, 1e-13, 1e-13, 0.0, newton=R.NEWTON_FULL)
    errs = []
    for h in (0.1, 0.05, 0.025):
        y, *_ = _run(
            heated_oscillator,
            [1.0, 0.0, 0.0],
            2.0,
            p,
            1e3,
            1e3,
            0.0,
            h0=h,
            h_max=h,
            newton=R.NEWTON_FULL,
            n_slow=1,
            newton_tol=1e-13,
        )
        errs.append(abs(y[0] - ref[0]))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(np.abs(orders - 5.0) < 0.3), orders


def test_dense_output_at_constant_interval():
    w, z = 2 * math.pi, 0.05
    y, stats, ot, oy = _run(linear_oscillator, [1.0, 0.0], 3.0, [w, z], 1e-8, 1e-10, 1e-3)
    assert np.allclose(ot, np.arange(len(ot)) * 1e-3, rtol=0, atol=1e-15) and len(ot) == 3001
    wd = w * math.sqrt(1 - z * z)
    ex = np.exp(-z * w * ot) * (np.cos(wd * ot) + z * w / wd * np.sin(wd * ot))
    assert np.abs(oy[:, 0] - ex).max() < 1e-6
    assert stats[common.S_ACCEPTED] < len(ot) / 3  # far fewer steps than outputs


def test_lightly_damped_oscillation_keeps_its_amplitude():
    """Over 200 periods of an undamped oscillator the energy stays within the tolerance."""
    w = 2 * math.pi
    y, *_ = _run(linear_oscillator, [1.0, 0.0], 200.0, [w, 0.0], 1e-6, 1e-9, 0.0)
    energy = y[0] ** 2 + (y[1] / w) ** 2
    assert abs(energy - 1.0) < 1e-3


def test_model_jacobian_is_used_and_agrees_with_differences():
    """Van der Pol with its analytic Jacobian: no right-hand-side calls for Jacobians, and the
    same solution as with forward differences, to the tolerance."""
    rtol = 1e-6
    ya, sa, ota, oya = _run(van_der_pol, [2.0, 0.0], 3000.0, [1000.0], rtol, rtol, 30.0, jac=van_der_pol_jac)
    yd, sd, otd, oyd = _run(van_der_pol, [2.0, 0.0], 3000.0, [1000.0], rtol, rtol, 30.0)
    assert sa[common.S_JEV] > 0 and sa[common.S_FEV] < sd[common.S_FEV]
    assert np.abs(oya - oyd).max() < 50 * rtol * np.abs(oyd).max()


def test_full_newton_step_with_kinematic_rows_eliminated_is_the_full_systems_step():
    """The reduced full-Newton correction (point mass: 4 kinematic rows eliminated, 15 unknowns)
    equals the step of the full 27 x 27 system, solved independently by numpy after row and
    column equilibration, from a starting guess that violates the kinematic rows; and the
    iteration converges quadratically (the correction at least squares each time until roundoff)."""
    import frbfast.runup as ru
    from frbfast.cases import load_case
    from frbfast.models import contract, point_mass

    case = load_case("point_mass", {})
    p = point_mass.pack_params(case)
    tab = ru.load_table(case, "table")
    work = np.zeros(point_mass.N_WORK)
    n = point_mass.N_STATE
    rhs_packed, jac_packed, _ = point_mass.compiled(contract.method_code(case))
    # a state off the centre: the model's equilibrium-free state after a short run-up
    y = ru.runup(case, t_end=0.02, progress=False).y[-1].copy()
    t, h = 0.02, 3e-5
    scale = 1e-10 + 1e-3 * np.abs(y)
    Z0 = np.random.default_rng(1).normal(size=(3, n)) * scale

    def stage_rhs(Z):
        F = np.empty((3, n))
        for k in range(3):
            rhs_packed(t + RC.C[k] * h, y + Z[k], p, tab, work, F[k])
        return F

    def update(Z, n_kin):
        F = stage_rhs(Z)
        m3 = 3 * (n - n_kin)
        Js = np.empty((3, n, n))
        RN.stage_jacobians(
            rhs_packed, jac_packed, 1, t, h, y, Z, F, p, tab, work, scale, Js, np.empty(n), np.empty(n), np.empty(n), np.empty(n)
        )
        M3, piv3 = np.empty((m3, m3)), np.empty(m3, np.int64)
        assert RN.full_newton_factor(n_kin, h, Js, M3, piv3)
        dw = RN.full_newton_update(n_kin, h, Z, F, Js, M3, piv3, np.empty(m3), np.empty((3, max(n_kin, 1))), scale)
        return dw, Js

    Z = Z0.copy()
    _, Js = update(Z, point_mass.N_KINEMATIC)
    F = stage_rhs(Z0)
    M = np.eye(3 * n) - h * np.kron(RC.A_RK, np.eye(n)) @ np.block(
        [[Js[k] if k == i else np.zeros((n, n)) for k in range(3)] for i in range(3)]
    )
    G = (Z0 - h * RC.A_RK @ F).ravel()
    S = np.tile(scale, 3)
    dz = S * np.linalg.solve(M * S[None, :] / S[:, None], -G / S)
    assert np.abs((Z - Z0).ravel() - dz).max() / np.abs(dz).max() < 1e-8
    dws = [update(Z, point_mass.N_KINEMATIC)[0] for _ in range(4)]
    assert dws[0] < 0.1, dws  # in Newton's quadratic regime: a linear rate would show
    for a, b in zip(dws, dws[1:]):
        assert b < max(a * a, 1e-9), dws


@pytest.mark.parametrize("shift", [3.7, complex(2.5, -1.8)])
@pytest.mark.parametrize("m", [0, 1, 4])
def test_the_shifted_systems_with_kinematic_rows_eliminated_solve_the_whole_system(shift, m):
    """(s I - J) w = r, J with m kinematic rows (x_i' = v_i, v_i the state m later), solved through
    the reduced (n - m) factorisation of the simplified iteration against numpy's whole solve."""
    rng = np.random.default_rng(m)
    n = 2 * m + 3
    J = rng.normal(size=(n, n))
    J[:m] = 0.0
    for i in range(m):
        J[i, m + i] = 1.0
    dtype = complex if isinstance(shift, complex) else float
    r = (rng.normal(size=n) + (1j * rng.normal(size=n) if dtype is complex else 0)).astype(dtype)
    LU = np.empty((n - m, n - m), dtype)
    piv = np.empty(n - m, np.int64)
    RL.shifted(J, shift, m, LU)
    assert common.lu_factor(LU, piv)
    w = r.copy()
    RL.solve_shifted(LU, piv, J, m, shift, w)
    expect = np.linalg.solve(shift * np.eye(n) - J, r)
    assert np.abs(w - expect).max() <= 1e-12 * np.abs(expect).max()
