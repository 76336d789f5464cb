"""Finite-element shafts against analytic beam theory, gyroscopics, reduction and bad input."""

import math

import numpy as np
import pytest

from frbfast.models import beam as B
from frbfast.params import ParameterError

E, RHO, R, L = 210e9, 7800.0, 5e-3, 0.5  # slender steel shaft (L / R = 100)
A, I = math.pi * R**2, math.pi * R**4 / 4


def _planar(freq):
    """Each bending frequency of a non-rotating axisymmetric shaft appears twice (x and y planes)."""
    f = np.sort(freq)
    assert np.allclose(f[0::2], f[1::2], rtol=1e-8)
    return f[0::2]


def _uniform(n_el, supports, shear=False, rotary=False, r=R, length=L):
    s = B.Section(length=length, r_outer=r, density=RHO, youngs_modulus=E, n_elements=n_el)
    return B.assemble([s], supports=supports, shear=shear, rotary_inertia=rotary)


def test_pinned_pinned_frequencies_converge_at_fourth_order():
    exact = [(k * math.pi / L) ** 2 * math.sqrt(E * I / (RHO * A)) / (2 * math.pi) for k in (1, 2, 3)]
    errs = []
    for n in (4, 8, 16):
        rot = _uniform(n, [B.Support(0, "hinge"), B.Support(n, "hinge")])
        f = _planar(rot.modes()[0])[:3]
        errs.append(np.abs(f - exact) / exact)
    assert errs[-1].max() < 1e-4
    order = math.log2(errs[0][0] / errs[1][0]), math.log2(errs[1][0] / errs[2][0])
    assert all(3.7 < o < 4.3 for o in order), order


def test_clamped_free_frequencies():
    beta_l = (1.8751040687, 4.6940911330, 7.8547574382)
    exact = [b**2 * math.sqrt(E * I / (RHO * A * L**4)) / (2 * math.pi) for b in beta_l]
    errs = []
    for n in (5, 10, 20):
        rot = _uniform(n, [B.Support(0, "clamp")])
        f = _planar(rot.modes()[0])[:3]
        errs.append(np.abs(f - exact) / exact)
    assert errs[-1].max() < 2e-5
    assert 3.5 < math.log2(errs[1][1] / errs[2][1]) < 4.5


def test_timoshenko_option_matches_timoshenko_theory_on_a_thick_beam():
    """Pinned-pinned thick beam (L / R = 5): frequency equation with shear and rotary inertia,
    EI k^4 - w^2 (rho A + rho I k^2 (1 + E / (kappa G))) + w^4 rho^2 I / (kappa G) = 0, k = n pi / L."""
    r, length, nu = 0.02, 0.1, 0.3
    a, i = math.pi * r**2, math.pi * r**4 / 4
    G = E / (2 * (1 + nu))
    kap = 6 * (1 + nu) / (7 + 6 * nu)
    exact = []
    for n in (1, 2):
        k = n * math.pi / length
        c2, c1, c0 = RHO**2 * i / (kap * G), -(RHO * a + RHO * i * k * k * (1 + E / (kap * G))), E * i * k**4
        w2 = (-c1 - math.sqrt(c1 * c1 - 4 * c2 * c0)) / (2 * c2)
        exact.append(math.sqrt(w2) / (2 * math.pi))
    errs = []
    for n in (20, 40, 80):
        rot = _uniform(n, [B.Support(0, "hinge"), B.Support(n, "hinge")], shear=True, rotary=True, r=r, length=length)
        f = _planar(rot.modes()[0])[:2]
        errs.append(np.abs(f - exact) / exact)
    assert errs[-1].max() < 2e-4  # converges to the theory, at second order (static shape functions)
    assert all(1.8 < math.log2(errs[k][1] / errs[k + 1][1]) < 2.2 for k in range(2))
    eb = _planar(_uniform(40, [B.Support(0, "hinge"), B.Support(40, "hinge")], r=r, length=length).modes()[0])[:2]
    assert np.all(eb > 1.05 * f)  # shear and rotary inertia lower a thick beam's frequencies


def test_disk_on_a_cantilever_splits_into_forward_and_backward_whirl():
    """A disk on a massless cantilever: (k11 - m w^2)(k22 - Id w^2 + Ip W w) - k12^2 = 0, whose
    positive roots are forward whirl and negative ones backward."""
    length, m, Ip, Id = 0.2, 2.0, 4e-3, 2.2e-3
    s = B.Section(length=length, r_outer=R, density=1e-9, youngs_modulus=E)
    rot = B.assemble([s], disks=[B.Disk(1, m, Ip, Id)], supports=[B.Support(0, "clamp")])
    k11, k12, k22 = 12 * E * I / length**3, -6 * E * I / length**2, 4 * E * I / length
    for speed in (0.0, 500.0, 3000.0):
        poly = np.polymul([-m, 0, k11], [-Id, Ip * speed, k22]) - np.array([0, 0, 0, 0, k12**2])
        roots = np.sort(np.roots(poly).real)
        fwd = roots[roots > 0] / (2 * math.pi)
        bwd = np.sort(-roots[roots < 0]) / (2 * math.pi)
        f, _, dirs, _ = rot.modes(speed)
        if speed == 0.0:
            assert np.allclose(_planar(f), fwd, rtol=1e-6) and np.allclose(fwd, bwd, rtol=1e-9)
            continue
        got_f = np.sort([x for x, d in zip(f, dirs) if d == "forward"])
        got_b = np.sort([x for x, d in zip(f, dirs) if d == "backward"])
        assert np.allclose(got_f, fwd, rtol=1e-6) and np.allclose(got_b, bwd, rtol=1e-6)
        assert got_f[-1] > got_b[-1]  # gyroscopic stiffening of the forward tilt mode


def _demonstrator_like(n_modes=None):
    secs = [B.Section(0.06, 4e-3, n_elements=4), B.Section(0.006, 6e-3, n_elements=1), B.Section(0.045, 3e-3, n_elements=4)]
    rot = B.assemble(
        secs, supports=[B.Support(0, "hinge"), B.Support(7, "spring", k=2e6, c=50.0)], bearing_nodes=[7], unbalance_kgm=2e-8
    )
    return rot if n_modes is None else rot.reduce(n_modes)


def test_craig_bampton_keeps_the_lowest_frequencies_and_the_bearing_dof():
    full = _demonstrator_like()
    f_full = full.modes(1000.0)[0][:4]
    errs = []
    for nm in (2, 4, 8):
        red = _demonstrator_like(nm)
        assert red.dof[:2] == ["n7.x", "n7.y"] and red.bearings == [(0, 1)]
        errs.append(np.abs(red.modes(1000.0)[0][:4] - f_full) / f_full)
    assert errs[-1].max() < 1e-4 and errs[0].max() > errs[-1].max()
    # static deflection under gravity at the bearing is exact (the constraint modes)
    q_full = np.linalg.solve(full.K, 9.81 * full.gravity)
    q_red = np.linalg.solve(_demonstrator_like(4).K, 9.81 * _demonstrator_like(4).gravity)
    assert abs(q_red[0] - q_full[full.bearings[0][0]]) < 1e-9 * abs(q_full[full.bearings[0][0]])


def test_bad_rotor_input_is_named():
    with pytest.raises(ParameterError, match="section 0: length = 0"):
        B.assemble([B.Section(0.0, 1e-3)])
    with pytest.raises(ParameterError, match="r_inner = 0.002 m with r_outer = 0.001 m"):
        B.assemble([B.Section(0.1, 1e-3, r_inner=2e-3)])
    with pytest.raises(ParameterError, match="disk node = 5: out of range; the shaft has nodes 0 .. 2"):
        B.assemble([B.Section(0.1, 1e-3, n_elements=2)], disks=[B.Disk(5, 1.0)])
    with pytest.raises(ParameterError, match="bearing node = 3: out of range"):
        B.assemble([B.Section(0.1, 1e-3, n_elements=2)], bearing_nodes=[3])
    with pytest.raises(ParameterError, match="translations are fixed"):
        B.assemble([B.Section(0.1, 1e-3)], supports=[B.Support(1, "hinge")], bearing_nodes=[1])
    with pytest.raises(ParameterError, match="n_modes = 99"):
        _demonstrator_like(99)
    with pytest.raises(ParameterError, match="bearing_dof: no DOF named 'z'"):
        B.from_matrices(np.eye(2), np.eye(2), bearing_dof=[("q0", "z")])
