"""The finite-length Reynolds solver (builders/reynolds.py) against independent truth.

Grid convergence (second order, Richardson), the short-bearing limits at lam = 0 (the exact
solver) and at lam > 0 (the flux-continuous short form, not the clipped one), the long-bearing
limit (the full-Sommerfeld closed form) and Raimondi and Boyd's finite-bearing design table.
"""

import math

import numpy as np
import pytest

from frbfast.builders import free_boundary
from frbfast.builders import reynolds as R
from frbfast.film import exact


def _exact(eps, alpha, lam):
    out = np.empty(5)
    exact.integrals(eps, alpha, lam, out)
    return out


def _force_error(I, ref):
    """Relative error of the pressure-force vector (G_n, G_t)."""
    return math.hypot(I[0] - ref[0], I[1] - ref[1]) / math.hypot(ref[0], ref[1])


def test_second_order_in_the_grid_and_richardson_error_below_1e_4():
    eps, alpha, lam, ld = 0.5, 1.0, 0.5, 0.67  # a thesis inner film, cavitated band inside
    grids = [R.Grid(128, 16), R.Grid(256, 32), R.Grid(512, 64)]  # the last: the default
    G = np.array([R.solve(eps, alpha, lam, ld, g).integrals[:2] for g in grids])
    d1, d2 = G[1] - G[0], G[2] - G[1]
    order = np.log2(np.abs(d1 / d2))
    assert np.all((order > 1.8) & (order < 2.2)), order
    # Richardson: the error of the default grid's solution, (fine - coarse) / 3, relative to the force
    err = np.hypot(*(d2 / 3.0)) / np.hypot(*G[2])
    assert err < 1e-4, err


@pytest.mark.parametrize("eps, alpha", [(0.5, 1.0), (0.8, 2.0), (0.3, -0.5)])
def test_short_bearing_limit_at_lam_0_is_the_exact_solver_with_error_of_order_ld_squared(eps, alpha):
    ref = _exact(eps, alpha, 0.0)
    errs = [_force_error(R.solve(eps, alpha, 0.0, ld, R.Grid(512, 16)).integrals, ref) for ld in (0.1, 0.05)]
    assert errs[0] < 0.05
    assert 3.0 < errs[0] / errs[1] < 5.0, errs  # halving L/D divides the error by about 4


@pytest.mark.parametrize("eps, alpha, lam", [(0.5, 1.0, 0.5), (0.8, 2.0, 2.0)])
def test_short_limit_with_a_margin_is_the_flux_continuous_form_not_the_clipped_one(eps, alpha, lam):
    flux = R.short_flux_continuous(eps, alpha, lam)
    clipped = _exact(eps, alpha, lam)
    errs = [_force_error(R.solve(eps, alpha, lam, ld, R.Grid(512, 32)).integrals, flux) for ld in (0.1, 0.05)]
    assert 3.0 < errs[0] / errs[1] < 5.0, errs
    fin = R.solve(eps, alpha, lam, 0.05, R.Grid(512, 32)).integrals
    assert _force_error(fin, clipped) > 3.0 * _force_error(fin, flux)
    # the full-film shear fraction differs most: the flux-continuous band is narrower
    assert abs(fin[2] / flux[2] - 1.0) < 5e-3
    assert abs(clipped[2] / flux[2] - 1.0) > 0.05


def test_flux_continuous_form_at_its_own_limits():
    """lam above max g: no cavitation (equal to the clipped rule's full film); lam -> 0: the half film."""
    eps, alpha = 0.6, 0.7
    gmax = float(
        np.max(np.cos(np.linspace(-np.pi, np.pi, 20001) - alpha) / (1 + eps * np.cos(np.linspace(-np.pi, np.pi, 20001))) ** 3)
    )
    np.testing.assert_allclose(
        R.short_flux_continuous(eps, alpha, 1.01 * gmax), _exact(eps, alpha, 1.01 * gmax), rtol=1e-9, atol=1e-12
    )
    np.testing.assert_allclose(R.short_flux_continuous(eps, alpha, 1e-12)[:3], _exact(eps, alpha, 0.0)[:3], rtol=1e-5)


def _full_sommerfeld(eps, alpha):
    """beta (G_n, G_t) of the infinitely long, uncavitated film, from the Sommerfeld integrals
    int H^-3, int cos/H^3, int cos^2/H^3, int sin^2/H^3 (H = 1 + eps cos psi), closed forms:
    the 1-D Reynolds equation d/dpsi (H^3 dpi/dpsi) = 2 cos(psi - alpha) integrated twice."""
    s = math.sqrt(1 - eps**2)
    I2 = 2 * math.pi / s**3
    I3 = math.pi * (2 + eps**2) / s**5
    C1 = (I2 - I3) / eps  # int cos / H^3
    C2 = (2 * math.pi / s - 2 * I2 + I3) / eps**2  # int cos^2 / H^3
    S2 = math.pi / s**3  # int sin^2 / H^3
    c = 2 * C1 / I3  # periodicity of the wedge part
    return np.array([1.5 * math.cos(alpha) * (-2 * S2), 1.5 * math.sin(alpha) * (c * C1 - 2 * C2)])


def test_sommerfeld_integrals_are_right():
    eps = 0.45
    psi = np.linspace(0, 2 * np.pi, 4096, endpoint=False)
    H = 1 + eps * np.cos(psi)
    w = 2 * np.pi / psi.size
    s = math.sqrt(1 - eps**2)
    assert np.sum(H**-3) * w == pytest.approx(math.pi * (2 + eps**2) / s**5, rel=1e-12)
    assert np.sum(np.sin(psi) ** 2 / H**3) * w == pytest.approx(math.pi / s**3, rel=1e-12)
    C2 = (2 * math.pi / s - 2 * 2 * math.pi / s**3 + math.pi * (2 + eps**2) / s**5) / eps**2
    assert np.sum(np.cos(psi) ** 2 / H**3) * w == pytest.approx(C2, rel=1e-12)


@pytest.mark.parametrize("eps, alpha", [(0.4, -math.pi / 2), (0.6, 0.0), (0.5, 1.0)])
def test_long_bearing_limit_is_the_full_sommerfeld_solution(eps, alpha):
    ref = _full_sommerfeld(eps, alpha)
    G = {ld: R.solve(eps, alpha, math.inf, ld, R.Grid(256, 128)).integrals[:2] * ld**2 for ld in (4.0, 8.0)}
    errs = [_force_error(G[ld], ref) for ld in (4.0, 8.0)]
    assert 1.9 < errs[0] / errs[1] < 2.1, errs  # edge losses of order D / L
    # extrapolated in D / L, the edge loss goes: what is left is the grid and O((D/L)^2)
    assert _force_error(2.0 * G[8.0] - G[4.0], ref) < 2e-3


# Raimondi, A. A. and Boyd, J. (1958), "A solution for the finite journal bearing and its application
# to analysis and design", ASLE Transactions 1, 159-209: the full (360 degree) bearing with an axial
# groove at the widest gap and the Reynolds condition. Sommerfeld number S = (mu N / P)(R / C)^2
# against eps for L/D = 1, 1/2, 1/4 (as tabulated in Shigley's Mechanical Engineering Design, table
# 12-3 there, and transcribed in ibell/pdsim, PDSim/core/bearings.py) and the attitude angle for
# L/D = 1 (same table). Printed to three significant figures (attitude to 0.01 degree).
RB_EPS = [0.1, 0.2, 0.4, 0.6, 0.8, 0.9]
RB_S = {
    1.0: [1.33, 0.631, 0.264, 0.121, 0.0446, 0.0188],
    0.5: [4.31, 2.03, 0.779, 0.319, 0.0923, 0.0313],
    0.25: [16.2, 7.57, 2.83, 1.07, 0.261, 0.0736],
}
RB_PHI_LD1 = [79.5, 74.02, 63.10, 50.58, 36.24, 26.45]


def _sommerfeld_and_attitude(eps, ld):
    """Steady journal at speed w in a fixed bearing: eps_dot = phi_dot = 0, wbar = w/2, so
    V = eps w / 2, alpha = -pi/2, W = mu R L^3 V |G| / C^2, and S = 1 / (2 pi (L/D)^2 eps |G|)."""
    s = R.solve(eps, -math.pi / 2, 0.0, ld, R.Grid(256, 32), supply_line=True)
    G = math.hypot(s.G_n, s.G_t)
    return 1.0 / (2 * math.pi * ld**2 * eps * G), math.degrees(math.atan2(abs(s.G_t), abs(s.G_n)))


@pytest.mark.parametrize("ld", [1.0, 0.5, 0.25])
def test_raimondi_boyd_sommerfeld_number_and_attitude(ld):
    """Within their printed precision (half a unit in the third figure, <= 0.4 %) at 11 of these
    18 points; the others are 0.5 % to 1.4 % off (largest: eps = 0.4 at L/D = 1, S 0.2604 against
    0.264, attitude 62.57 against 63.10 degrees). Those values are grid-converged here (256 x 32
    and 512 x 64 agree to 1e-4), and an independent finite-difference solution found the same
    S = 0.261 and 62.6 degrees at that point: the 1958 relaxation grids were coarse. Hence 1.5 %
    in S and 0.6 degree in the attitude (elsewhere within 0.16 degree)."""
    for i, eps in enumerate(RB_EPS):
        S, phi = _sommerfeld_and_attitude(eps, ld)
        assert S == pytest.approx(RB_S[ld][i], rel=0.015), (ld, eps, S)
        if ld == 1.0:
            assert phi == pytest.approx(RB_PHI_LD1[i], abs=0.6), (eps, phi)


def test_bad_inputs_are_named():
    with pytest.raises(ValueError, match="eps"):
        R.solve(1.0, 0.0, 0.0, 0.5)
    with pytest.raises(ValueError, match="lam"):
        R.solve(0.5, 0.0, -1.0, 0.5)
    with pytest.raises(ValueError, match="length_ratio"):
        R.solve(0.5, 0.0, 0.0, 0.0)


@pytest.mark.parametrize("eps, alpha, lam, ld", [(0.5, 1.0, 0.5, 0.67), (0.8, 2.0, 0.0, 0.64), (0.3, -0.5, math.inf, 1.0)])
def test_pressure_gradient_torque_difference_is_the_load_couple(eps, alpha, lam, ld):
    """The two surfaces' pressure-gradient shear torques differ by e W sin(phi): Q, integrated from
    the field's gradient, against (4/3) eps G_t from its force (second order apart)."""
    coarse, fine = (R.solve(eps, alpha, lam, ld, g) for g in (R.Grid(128, 16), R.Grid(256, 32)))
    gap = [abs(s.Q / (4.0 / 3.0 * eps * s.G_t) - 1.0) for s in (coarse, fine)]
    assert gap[1] < 2e-4, gap
    assert 3.5 < gap[0] / gap[1] < 4.5, gap  # second order


@pytest.mark.parametrize("eps, alpha, lam", [(0.6, 0.4, 0.3), (0.9, 2.2, 2.0), (0.3, -1.7, 0.05)])
def test_warm_starts_give_the_same_solution_in_fewer_steps(eps, alpha, lam):
    """The active-set iteration converges to the one solution of the complementarity problem from any
    start: started from a neighbouring state's cavitated set, or from this state's on the half grid
    (prolonged), it returns the cold start's pressures bit for bit; the half grid's start saves steps."""
    grid, half = R.Grid(128, 16), R.Grid(64, 8)
    cold = R.solve(eps, alpha, lam, 0.6, grid)
    coarse = R.solve(eps, alpha, lam, 0.6, half)
    from_half = R.solve(eps, alpha, lam, 0.6, grid, warm=coarse)
    from_neighbour = R.solve(eps, alpha, 1.5 * lam, 0.6, grid)
    again = R.solve(eps, alpha, lam, 0.6, grid, warm=from_neighbour)
    assert np.array_equal(from_half.pressure, cold.pressure) and np.array_equal(again.pressure, cold.pressure)
    assert from_half.active_set_steps < cold.active_set_steps
    assert from_half.cavitated.any() and not from_half.cavitated.all()


def test_prolonged_cavitated_set():
    """Half-grid nodes keep their flag; a node between two (in psi, periodic, or in zeta) is cavitated
    only where both are; next to the film's edge (never cavitated) it is not."""
    c = np.zeros((4, 3), dtype=bool)
    c[1, :] = True
    c[2, :2] = True
    c[3, 0] = True
    f = R._prolonged(c)
    assert f.shape == (8, 6)
    assert np.array_equal(f[0::2, 0::2], c)
    assert np.array_equal(f[3, 0::2], c[1] & c[2]) and np.array_equal(f[7, 0::2], c[3] & c[0])
    assert f[2, 1] and f[2, 3] and not f[2, 5]  # between zeta nodes 0-1 and 1-2; next to the edge


# ---------------------------------------------------------------- the shear integrals' full-film region


@pytest.mark.parametrize("eps", [0.2, 0.6, 0.9])
def test_a_full_film_has_petroffs_shear_integrals(eps):
    """No cavitation (lam huge): J = int dpsi / H = 2 pi / sqrt(1 - eps^2), K_n = 0 and
    K_t = -int cos(psi) / H = (2 pi / eps) (1 / sqrt(1 - eps^2) - 1), to rounding (closed forms)."""
    f = R.solve(eps, 1.0, 1e6, 0.7, R.Grid(256, 32))
    s = math.sqrt(1.0 - eps**2)
    assert f.J == pytest.approx(2 * math.pi / s, rel=1e-10)
    assert abs(f.K_n) < 1e-10 and f.K_t == pytest.approx(2 * math.pi / eps * (1 / s - 1), rel=1e-9)


@pytest.mark.parametrize("eps, alpha", [(0.5, 1.0), (0.8, 2.0)])
def test_the_shear_integrals_tend_to_the_short_films_at_lam_0(eps, alpha):
    """At lam = 0 the short film cavitates across the whole width wherever its pressure would be
    negative: the finite film's J, K_n, K_t tend to the exact solver's as L/D falls, at first order (the
    finite film's free boundary bends over an axial length, L/D of the circumference; the forces, which
    that zone does not carry, converge at second order)."""
    ref = _exact(eps, alpha, 0.0)[2:5]
    errs = [np.max(np.abs(R.solve(eps, alpha, 0.0, ld, R.Grid(512, 32)).integrals[2:5] - ref)) / ref[0] for ld in (0.2, 0.1)]
    assert 1.6 < errs[0] / errs[1] < 2.5 and errs[1] < 0.07, errs


def test_a_cavitated_zone_off_the_mid_plane_still_counts_its_full_film():
    """Just past the thinnest film the cavitated nodes lie at the edges while the mid-plane still carries
    pressure (the shape a band about the mid-plane cannot describe). J against an independent estimate,
    the count of the full nodes' control volumes (first order in the grid): the two converge together as
    the grid refines, and J at the tables' 256 x 32 grid is within 0.5 % of its value at 512 x 64, where a
    band about the mid-plane was 6.9 % low (4.561)."""
    eps, alpha, lam, ld = 0.6, math.pi / 2, 0.0, 0.667

    def both(n):
        f = R.solve(eps, alpha, lam, ld, R.Grid(n, n // 8))
        w = f.pressure + lam
        m = w.shape[1] - 1
        vol = np.full(m + 1, 1.0 / m)
        vol[0] = vol[m] = 0.5 / m
        full = (w > 0).astype(float)
        full[:, m] = np.maximum(full[:, m], full[:, m - 1])
        H = 1.0 + eps * np.cos(f.psi)
        xi = 2 * math.pi * np.arange(n) / n  # psi = xi + b sin(xi): the solver's stretched grid
        dpsi = (1.0 + R.default_stretch(eps) * np.cos(xi)) * 2 * math.pi / n
        return f, float(np.sum((full @ vol) / H * dpsi))

    f, count = both(256)
    w = f.pressure + lam
    m = w.shape[1] - 1
    edge_lines = [j for j in range(w.shape[0]) if w[j, 0] > 0 and np.any(w[j, :m] <= 0)]
    assert len(edge_lines) >= 5  # the mid-plane full, cavitated nearer the edge
    f2, count2 = both(512)
    assert abs(f2.J - count2) < abs(f.J - count)  # the two estimates approach each other
    assert abs(f.J / f2.J - 1.0) < 5e-3 and abs(f.J / 4.561 - 1.0) > 0.06


def test_the_level_set_places_a_straight_free_boundary_to_second_order():
    """A synthetic field whose free boundary is the line zeta = 0.37 + 0.2 sin(psi) (w = (zeta - zeta_b)^2
    on the full side, the contact's zero slope, 0 on the cavitated side): the full measure on the lines
    converges at second order to the exact 1 - zeta_b (band shape) as the grid refines."""
    errs = []
    for n, m in ((64, 16), (128, 32), (256, 64)):
        psi = 2 * math.pi * np.arange(n) / n
        zeta = np.linspace(0.0, 1.0, m + 1)
        zb = 0.37 + 0.2 * np.sin(psi)
        w = np.where(zeta[None, :] > zb[:, None], (zeta[None, :] - zb[:, None]) ** 2, 0.0)
        measure = np.sum(free_boundary.full_film_weights(w, 1.0 / m), axis=1)
        errs.append(abs(np.mean(measure) - np.mean(1.0 - zb)))
    order = math.log2(errs[0] / errs[1]), math.log2(errs[1] / errs[2])
    assert min(order) > 1.7, (errs, order)
