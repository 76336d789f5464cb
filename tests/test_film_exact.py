"""The exact film solver against independent truth: scipy quadrature of p(theta, z), closed
forms of classical short-bearing theory, symmetry and limits."""

import math

import numpy as np
import pytest
from scipy import integrate, optimize

from frbfast import film
from frbfast.film import exact, shape

C, L, R, MU = 15e-6, 4e-3, 3.0075e-3, 12e-3
GEO = dict(clearance=C, length=L, radius=R, viscosity=MU)
KEYS = ("fx", "fy", "drag_x", "drag_y", "torque_inner", "torque_outer", "peak_pressure", "min_pressure")


def _vec(res):
    return np.array([getattr(res, k) for k in KEYS])


def _random_state(rng, eps_max=0.995):
    eps = rng.uniform(0.0, eps_max)
    ph = rng.uniform(-math.pi, math.pi)
    vx, vy = rng.normal(0.0, 2e-3, 2)
    return dict(
        dx=eps * C * math.cos(ph),
        dy=eps * C * math.sin(ph),
        vx=vx,
        vy=vy,
        w_inner=rng.uniform(0, 3000.0),
        w_outer=rng.uniform(0, 1000.0),
    )


def _rel(a, b):
    """Component-wise error relative to the size of each physical group (forces, drags, torques, p)."""
    scale = np.array([np.hypot(b[0], b[1])] * 2 + [np.hypot(b[2], b[3])] * 2 + [abs(b[4])] + [abs(b[5])] + [abs(b[6])] * 2)
    return np.abs(a - b) / np.maximum(scale, 1e-300)


@pytest.mark.parametrize("seed", range(4))
def test_closed_form_matches_quadrature_of_pressure_field(seed):
    """lambda = 0 (literal thesis): closed form vs adaptive quadrature of p(theta, z), 1e-10."""
    rng = np.random.default_rng(seed)
    st = _random_state(rng)
    kw = dict(GEO, **st, cavitation_margin=0.0)
    a = _vec(film.evaluate(**kw))
    b = _vec(film.evaluate(**kw, method="quadrature"))
    assert np.all(_rel(a, b) < 1e-10), _rel(a, b)


@pytest.mark.parametrize("seed", range(4))
def test_cavitation_margin_matches_quadrature_of_pressure_field(seed):
    """lambda > 0: closed form across the width, quadrature around, vs scipy: 1e-8."""
    rng = np.random.default_rng(100 + seed)
    st = _random_state(rng)
    kw = dict(GEO, **st, edge_pressure=2e6)
    # choose a margin that puts lambda inside the cavitating range
    probe = film.evaluate(**kw, cavitation_margin=1.0)
    gmax, _ = shape.g_extremes(probe.eps, probe.alpha)
    P0 = 1.0 / probe.lam
    kw["cavitation_margin"] = min(rng.uniform(0.02, 0.9) * gmax * P0, 2e6)
    a_res = film.evaluate(**kw)
    assert 0 < a_res.lam < gmax
    a = _vec(a_res)
    b = _vec(film.evaluate(**kw, method="quadrature"))
    assert np.all(_rel(a, b) < 1e-8), _rel(a, b)


def _psi_truth(eps, alpha, lam):
    """1-D adaptive quadrature in psi of the integrals' definitions (no gamma substitution)."""

    def parts(psi):
        g = math.cos(psi - alpha) / (1 + eps * math.cos(psi)) ** 3
        if g <= lam:
            return -g, 1.0
        zc = math.sqrt(1 - lam / g) if lam > 0 else 1.0
        return -g * (1 - zc**3), 1 - zc

    one = lambda p: 1 + eps * math.cos(p)
    fs = [
        lambda p: math.cos(p) * parts(p)[0],
        lambda p: math.sin(p) * parts(p)[0],
        lambda p: parts(p)[1] / one(p),
        lambda p: parts(p)[1] * math.sin(p) / one(p),
        lambda p: -parts(p)[1] * math.cos(p) / one(p),
    ]
    # break points where g = lambda, from a dense scan
    grid = np.linspace(0, 2 * math.pi, 4001)
    gv = np.cos(grid - alpha) / (1 + eps * np.cos(grid)) ** 3 - lam
    gl = lambda p: math.cos(p - alpha) / (1 + eps * math.cos(p)) ** 3 - lam
    pts = [optimize.brentq(gl, grid[i], grid[i + 1], xtol=1e-15) for i in np.nonzero(np.sign(gv[1:]) != np.sign(gv[:-1]))[0]] + [
        math.pi
    ]
    return np.array([integrate.quad(f, 0, 2 * math.pi, points=pts, limit=4000, epsabs=1e-14, epsrel=1e-12)[0] for f in fs])


@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")
def test_dimensionless_integrals_over_random_points():
    """Many (eps, alpha, lambda) up to eps 0.995, including near the cavitation onset."""
    rng = np.random.default_rng(7)
    out = np.empty(5)
    worst = 0.0
    for _ in range(40):
        eps = rng.uniform(0, 0.995)
        alpha = rng.uniform(-math.pi, math.pi)
        gmax, _ = shape.g_extremes(eps, alpha)
        lam = gmax * rng.choice([0.0, rng.uniform(0, 1), rng.uniform(0.97, 1.0), 10 ** rng.uniform(-6, -2)])
        exact.integrals(eps, alpha, lam, out)
        t = _psi_truth(eps, alpha, lam)
        scale = np.array([np.hypot(t[0], t[1])] * 2 + [abs(t[2])] + [np.hypot(t[3], t[4]) + 1e-3 * abs(t[2])] * 2)
        worst = max(worst, float(np.max(np.abs(out - t) / scale)))
    assert worst < 1e-8


def test_large_margin_is_the_uncavitated_film():
    """lambda -> infinity: the full Sommerfeld short bearing, F_t = mu U L^3 pi eps / (2 C^2 s^3)."""
    w = 2000.0
    for eps in (0.1, 0.5, 0.9, 0.99):
        r = film.evaluate(
            **GEO, dx=eps * C, dy=0.0, w_inner=w, edge_pressure=1e12, cavitation_margin=1e12, torque="couette"
        )  # the Petroff (Couette) torque below
        s = math.sqrt(1 - eps**2)
        U = R * w
        ft = MU * U * L**3 * math.pi * eps / (2 * C**2 * s**3)
        assert math.isclose(r.fy, ft, rel_tol=1e-12)
        assert abs(r.fx) < 1e-12 * ft
        # shear: Petroff over the whole film, J = 2 pi / s
        r_in = R - C / 2
        assert math.isclose(r.torque_inner, -MU * w * r_in * r_in**2 * L * 2 * math.pi / (s * C), rel_tol=1e-12)
        full = film.evaluate(**GEO, dx=eps * C, dy=0.0, w_inner=w, shear="full_film", cavitation_margin=0.0, torque="couette")
        assert math.isclose(full.torque_inner, r.torque_inner, rel_tol=1e-12)


@pytest.mark.parametrize("eps", [0.05, 0.3, 0.6, 0.8, 0.95, 0.99])
def test_ocvirk_half_sommerfeld_journal_bearing(eps):
    """Ring held still, dp_c = 0, static load: the classical short-bearing load and attitude."""
    w = 1500.0
    r = film.evaluate(**GEO, dx=eps * C, dy=0.0, w_inner=w, w_outer=0.0, cavitation_margin=0.0)
    U = R * w
    s2 = 1 - eps**2
    W = MU * U * L**3 / (4 * C**2) * eps / s2**2 * math.sqrt(math.pi**2 * s2 + 16 * eps**2)
    assert math.isclose(r.force, W, rel_tol=1e-6 * 1e-3)
    # attitude: angle between the load (-film force) and the line of centres (+x here)
    attitude = math.atan2(-r.fy, -r.fx)
    assert math.isclose(abs(attitude), math.atan(math.pi * math.sqrt(s2) / (4 * eps)), rel_tol=1e-9)


def test_half_films_complement_each_other():
    """dp_c = 0: the film at alpha and at alpha + pi cavitate complementary halves, so their
    shear integrals add up to the full film 2 pi / s and their forces to the full-film force."""
    out1, out2, full = np.empty(5), np.empty(5), np.empty(5)
    for eps, alpha in [(0.2, 0.3), (0.7, -2.0), (0.97, 1.4)]:
        exact.half_film(eps, alpha, out1)
        exact.half_film(eps, alpha + math.pi, out2)
        exact.full_film(eps, alpha, full)
        s = math.sqrt(1 - eps**2)
        assert math.isclose(out1[2] + out2[2], 2 * math.pi / s, rel_tol=1e-13)
        # G at alpha + pi is the G of -g: forces of the two halves sum to the full film
        assert np.allclose(out1[:2] - out2[:2], full[:2], rtol=1e-12, atol=1e-12 * abs(full).max())


def test_symmetry_in_alpha():
    """g(-psi; alpha) = g(psi; -alpha): G_n, J, K_t even and G_t, K_n odd in alpha."""
    a, b = np.empty(5), np.empty(5)
    for eps, alpha, lr in [(0.4, 0.7, 0.3), (0.9, 2.5, 0.05), (0.99, 1.2, 0.8)]:
        gmax, _ = shape.g_extremes(eps, alpha)
        exact.integrals(eps, alpha, lr * gmax, a)
        exact.integrals(eps, -alpha, lr * gmax, b)
        assert np.allclose(a * [1, -1, 1, -1, 1], b, rtol=1e-11, atol=1e-11 * abs(a).max())


def test_pure_squeeze_opposes_motion():
    for margin in (0.0, 101325.0):
        for ph in (0.0, 1.0, -2.5):
            v = 1e-3 * np.array([math.cos(ph), math.sin(ph)])
            r = film.evaluate(
                **GEO, dx=0.5 * C * math.cos(ph), dy=0.5 * C * math.sin(ph), vx=v[0], vy=v[1], cavitation_margin=margin
            )
            f = np.array([r.fx, r.fy])
            assert f @ v < 0
            assert abs(f[0] * v[1] - f[1] * v[0]) < 1e-9 * np.linalg.norm(f) * np.linalg.norm(v)  # along v


def test_literal_thesis_forces_scale_with_viscosity_and_speed():
    st = dict(dx=0.6 * C, dy=0.2 * C, vx=1e-3, vy=-2e-3, w_inner=1200.0, w_outer=300.0)
    base = film.evaluate(**GEO, **st, cavitation_margin=0.0)
    visc = film.evaluate(**dict(GEO, viscosity=3 * MU), **st, cavitation_margin=0.0)
    fast = film.evaluate(**GEO, **dict(st, vx=2e-3, vy=-4e-3, w_inner=2400.0, w_outer=600.0), cavitation_margin=0.0)
    for other in (visc, fast):
        assert math.isclose(other.fx, 3 * base.fx if other is visc else 2 * base.fx, rel_tol=1e-12)
        assert math.isclose(other.fy, 3 * base.fy if other is visc else 2 * base.fy, rel_tol=1e-12)


def test_mean_and_thesis_wedge_agree_with_outer_surface_still():
    st = dict(dx=0.6 * C, dy=-0.3 * C, vx=1e-3, vy=1e-3, w_inner=1800.0, w_outer=0.0)
    a = film.evaluate(**GEO, **st, wedge="mean")
    b = film.evaluate(**GEO, **st, wedge="thesis")
    assert np.array_equal(_vec(a), _vec(b))
    c = film.evaluate(**GEO, **dict(st, w_outer=500.0), wedge="mean")
    d = film.evaluate(**GEO, **dict(st, w_outer=500.0), wedge="thesis")
    assert not math.isclose(c.fy, d.fy, rel_tol=1e-3)


def test_vectorised_evaluation_matches_scalar():
    rng = np.random.default_rng(3)
    states = [_random_state(rng, 0.95) for _ in range(5)]
    arr = {k: np.array([s[k] for s in states]) for k in states[0]}
    v = film.evaluate(**GEO, **arr)
    for i, s in enumerate(states):
        r = film.evaluate(**GEO, **s)
        assert v.fx[i] == r.fx and v.torque_outer[i] == r.torque_outer


def test_pressure_field_matches_peak_and_force():
    st = dict(dx=0.7 * C, dy=0.1 * C, w_inner=2000.0)
    r = film.evaluate(**GEO, **st)
    th = np.linspace(0, 2 * math.pi, 20001)
    p = film.pressure_field(th, 0.0, **GEO, **st)
    assert math.isclose(p.max(), r.peak_pressure, rel_tol=1e-6)
    assert p.min() >= r.min_pressure - 1e-9 and p.min() == pytest.approx(r.min_pressure, rel=1e-6)
