"""Helpers the run-up tests share (test helpers, not tests)."""

import numpy as np
import pytest

import frbfast.runup as ru
from frbfast.store import RunStore


def interrupted_run(monkeypatch, case, after=2, **runup_kw):
    """Run ``case`` (runup's keyword arguments) with Ctrl-C arriving right after the store's ``after``-th
    output chunk; the store's append is restored before returning."""
    calls = {"n": 0}
    real = RunStore.append

    def interrupt(self, t, y):
        real(self, t, y)
        calls["n"] += 1
        if calls["n"] == after:
            raise KeyboardInterrupt

    monkeypatch.setattr(RunStore, "append", interrupt)
    try:
        with pytest.raises(KeyboardInterrupt):
            ru.runup(case, progress=False, **runup_kw)
    finally:
        monkeypatch.setattr(RunStore, "append", real)


def point_mass_state(rng, p, ws, eps_inner, eps_outer):
    """A point-mass state (9) with the films at these eccentricity ratios in random directions, random
    velocities of the order of C w_s and the ring at 0.3 w_s."""
    from frbfast.film import dispatch
    from frbfast.models import point_mass as pmm

    ci, co = p[pmm.P_FI + dispatch.P_C], p[pmm.P_FO + dispatch.P_C]
    ai, ao = rng.uniform(0.0, 2.0 * np.pi, 2)
    xr, yr = eps_outer * co * np.cos(ao), eps_outer * co * np.sin(ao)
    xs, ys = xr + eps_inner * ci * np.cos(ai), yr + eps_inner * ci * np.sin(ai)
    return np.array([xs, ys, xr, yr, *(0.3 * ci * ws * rng.normal(size=4)), 0.3 * ws])


def assert_jacobian_is_forward_differences(model, t, y, p, tab, steps, n_kinematic=4):
    """The model's Jacobian at (t, y) is the forward differences of its right-hand side with these steps
    (each as the floats make it), bit for bit, with exact kinematic rows; the right-hand side it writes
    (a fused evaluation) the right-hand side's own."""
    n = y.size
    work = np.empty(model.n_work)
    f0, f_fused, fd, J = np.empty(n), np.full(n, np.nan), np.empty(n), np.empty((n, n))
    model.rhs(t, y, p, tab, work, f0)
    model.jac(t, y, f_fused, steps, p, tab, work, J)
    assert np.array_equal(f_fused, f0)
    kinematic = np.zeros((n_kinematic, n))
    kinematic[np.arange(n_kinematic), np.arange(n_kinematic) + n_kinematic] = 1.0
    assert np.array_equal(J[:n_kinematic], kinematic)
    for j in range(n):
        yp = y.copy()
        yp[j] += steps[j]
        model.rhs(t, yp, p, tab, work, fd)
        assert np.array_equal(J[n_kinematic:, j], (fd[n_kinematic:] - f0[n_kinematic:]) / (yp[j] - y[j])), j


def central_differences(rhs, t, y, p, tab, work, step):
    """d rhs / d y by central differences, column j with step ``step(j)``."""
    n = y.size
    Jc = np.empty((n, n))
    for j in range(n):
        h = step(j)
        fp, fm = np.empty(n), np.empty(n)
        yp, ym = y.copy(), y.copy()
        yp[j] += h
        ym[j] -= h
        rhs(t, yp, p, tab, work, fp)
        rhs(t, ym, p, tab, work, fm)
        Jc[:, j] = (fp - fm) / (2 * h)
    return Jc


def two_mass_rotor_case(pm1, pm2):
    """A 4-DOF matrix rotor of two uncoupled masses (pm1's shaft mass), journal a on pm1's FRB and b on
    pm2's, gravity and unbalance on both: run by the rotor model, each must move as its point mass."""
    from frbfast.models import beam as B
    from frbfast.models import rotor_frb

    m = pm1.shaft.m_shaft
    rot = B.from_matrices(
        np.diag([m, m, m, m]),
        np.zeros((4, 4)),
        bearing_dof=[("a.x", "a.y"), ("b.x", "b.y")],
        dof=["a.x", "a.y", "b.x", "b.y"],
        gravity=[m, 0, m, 0],
        unbalance_x=[1.0, 0, 1.0, 0],
        unbalance_y=[0, 1.0, 0, 1.0],
    )
    return rotor_frb.RotorCase(
        name="two",
        rotor=rot,
        frbs=(pm1.frb, pm2.frb),
        unbalance_scale=pm1.shaft.unbalance_kgm,
        **rotor_frb.run_options_of(pm1),
    )
