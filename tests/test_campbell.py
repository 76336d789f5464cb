"""The Campbell diagram's branch tracking, and the FRBs' exported stiffness and damping coefficients."""

import math

import numpy as np
import pytest

from frbfast import equilibrium, linear, params
from frbfast.cases import load_case
from frbfast.film import dispatch, packing
from frbfast.models import beam, frb, rotor_case


def _gyroscopic_pair(m_a, k_a, g_a, m_b, k_b, g_b):
    """Two uncoupled bodies, each M q'' + w G q' + K q = 0 on its own (x, y) with G = [[0, g], [-g, 0]]:
    whirl frequencies w = (sqrt(g^2 w_s^2 + 4 m k) +- g w_s) / (2 m), one rising, one falling."""
    M = np.diag([m_a, m_a, m_b, m_b])
    K = np.diag([k_a, k_a, k_b, k_b])
    G = np.zeros((4, 4))
    G[0, 1], G[1, 0], G[2, 3], G[3, 2] = g_a, -g_a, g_b, -g_b
    D = 1e-4 * K / math.sqrt(k_a / m_a)
    return beam.from_matrices(M, K, D=D, G=G, dof=["a.x", "a.y", "b.x", "b.y"])


def _analytic(m, k, g, ws, sign):
    return (math.sqrt(g * g * ws * ws + 4 * m * k) + sign * g * ws) / (2 * m) / (2 * math.pi)


def test_branches_cross_without_swapping():
    """Body a's falling branch (from 1 kHz) crosses body b's rising one (from 600 Hz): tracked by
    shape, each branch follows one body's closed form on both sides of the crossing."""
    m_a, k_a, g_a = 1.0, (2 * math.pi * 1000) ** 2, 1.5
    m_b, k_b, g_b = 1.0, (2 * math.pi * 600) ** 2, 0.6
    rot = _gyroscopic_pair(m_a, k_a, g_a, m_b, k_b, g_b)
    rpms = np.linspace(0.0, 40000.0, 41)
    branches = linear.track_branches(rpms, lambda rpm: rot.modes(rpm * params.RPM), 5000.0)
    assert len(branches) == 4
    expected = [(m_a, k_a, g_a, +1), (m_a, k_a, g_a, -1), (m_b, k_b, g_b, +1), (m_b, k_b, g_b, -1)]
    curves = [np.array([_analytic(m, k, g, r * params.RPM, s) for r in rpms]) for m, k, g, s in expected]
    crossed = False
    for b in branches:
        err = [np.max(np.abs(b["freq_hz"] - c) / c) for c in curves]
        assert min(err) < 1e-6, err  # the whole branch is one closed form
        assert len(set(b["direction"][1:])) == 1  # and keeps its whirl direction
    a_down, b_up = curves[1], curves[2]
    crossed = np.any(np.diff(np.sign(a_down - b_up)) != 0)
    assert crossed  # the test does go through a crossing


@pytest.fixture(scope="module")
def turbo():
    return rotor_case.build(load_case("turbocharger"))


def _frb_state(case, k, rpm):
    eq, dL = linear.frb_jacobian(case, rpm, k)
    c = case.frbs[k]
    tables = equilibrium.split_table(packing.run_tables([c.geometry], case.options, case.run.film))
    fi, fo = packing.frb_films(
        c.geometry,
        case.options,
        method=case.run.film,
        finite_offsets=packing.finite_offsets([c.geometry], case.options, case.run.film)[0],
    )
    return eq, dL, (fi, fo, tables)


def loads_tuple(films, case, inputs, ws):
    fi, fo, (tmeta, tdata) = films
    out = np.empty(frb.N_LOADS)
    xs, ys, vxs, vys, xr, yr, vxr, vyr, wr = inputs
    st = frb.BearingState(*(float(v) for v in (xs, ys, vxs, vys, ws, xr, yr, vxr, vyr, wr)))
    frb.calls_for(dispatch.method_of(fi)).loads(
        fi, fo, tmeta, tdata, case.drag, st, out, np.empty(dispatch.N_OUT), np.empty(dispatch.N_OUT), False
    )
    return out


def test_an_frbs_loads_are_its_films_at_the_motions_its_records_name(turbo):
    """[B.21] with the films' inputs written out by hand: the inner film sees the journal relative to the ring
    and the two speeds, the outer film the ring in the still housing (frb.inner_motion / outer_motion); the
    journal carries the inner film's pressure and drag, the ring the outer film's less those, and the ring's
    torque is the two films' torques on it. Exact: the same operations."""
    _, _, films = _frb_state(turbo, 0, 90000.0)
    fi, fo, _ = films
    C = turbo.frbs[0].geometry.C_inner
    ws, wr = 90000.0 * params.RPM, 30000.0 * params.RPM
    inputs = np.array([0.3 * C, -0.2 * C, 0.4 * C * ws, 0.1 * C * ws, 0.1 * C, 0.15 * C, -0.05 * C * wr, 0.2 * C * wr, wr])
    xs, ys, vxs, vys, xr, yr, vxr, vyr, _ = inputs
    oi, oo = np.empty(dispatch.N_OUT), np.empty(dispatch.N_OUT)
    tmeta, tdata = films[2]
    dispatch.calls_for(dispatch.method_of(fi)).outputs(
        fi, tmeta, tdata, dispatch.FilmMotion(xs - xr, ys - yr, vxs - vxr, vys - vyr, ws, wr), oi
    )
    dispatch.calls_for(dispatch.method_of(fo)).outputs(fo, tmeta, tdata, dispatch.FilmMotion(xr, yr, vxr, vyr, wr, 0.0), oo)
    journal = (oi[dispatch.O_FX] + oi[dispatch.O_DX], oi[dispatch.O_FY] + oi[dispatch.O_DY])
    ring = (oo[dispatch.O_FX] + oo[dispatch.O_DX] - journal[0], oo[dispatch.O_FY] + oo[dispatch.O_DY] - journal[1])
    want = np.array([*journal, *ring, oi[dispatch.O_TOUT] + oo[dispatch.O_TIN]])
    assert turbo.drag and np.all(np.abs(want) > 0)
    np.testing.assert_array_equal(loads_tuple(films, turbo, inputs, ws), want)


@pytest.mark.parametrize("rpm", [30000.0, 150000.0])
def test_exported_coefficients_reproduce_the_film_forces_of_small_motions(turbo, rpm):
    """Central differences of the FRB's loads about its operating point (an independent evaluation)
    against the eight coefficients of each film, both FRBs."""
    ws = rpm * params.RPM
    for k in range(2):
        eq, dL, films = _frb_state(turbo, k, rpm)
        co = linear.film_coefficients(dL)
        y = eq.state()
        base = np.array([y[0], y[1], 0.0, 0.0, y[2], y[3], 0.0, 0.0, y[8]])
        C = turbo.frbs[k].geometry.C_inner
        for film, (qx, qy, vx, vy) in (
            ("inner", (frb.I_XS, frb.I_YS, frb.I_VXS, frb.I_VYS)),
            ("outer", (frb.I_XR, frb.I_YR, frb.I_VXR, frb.I_VYR)),
        ):
            scale = max(abs(v) for name, v in co[film].items() if name[0] == "k")
            cscale = max(abs(v) for name, v in co[film].items() if name[0] == "c")
            for j, (inp, step) in enumerate(((qx, 1e-5 * C), (qy, 1e-5 * C), (vx, 1e-5 * C * ws), (vy, 1e-5 * C * ws))):
                up, dn = base.copy(), base.copy()
                up[inp] += step
                dn[inp] -= step
                dF = (loads_tuple(films, turbo, up, ws) - loads_tuple(films, turbo, dn, ws)) / (2 * step)
                if film == "inner":
                    fx, fy = dF[frb.L_FXS], dF[frb.L_FYS]
                else:  # the outer film's force on the ring: F_r + F_s
                    fx, fy = dF[frb.L_FXR] + dF[frb.L_FXS], dF[frb.L_FYR] + dF[frb.L_FYS]
                kind, ref = ("k", scale) if j < 2 else ("c", cscale)
                b = "x" if j % 2 == 0 else "y"
                assert -fx == pytest.approx(co[film][f"{kind}x{b}"], abs=2e-3 * ref), (k, film, kind, b)
                assert -fy == pytest.approx(co[film][f"{kind}y{b}"], abs=2e-3 * ref), (k, film, kind, b)


def test_the_static_stiffness_matches_the_equilibrium_solver(turbo):
    """More weight on a point-mass FRB moves its operating point as the films' stiffnesses say:
    the journal relative to the ring by K_inner^-1 dW, the ring by K_outer^-1 dW (films in series),
    up to the ring speed's own change with load, which the coefficients hold fixed (measured here
    below 1 % of the motion)."""
    rpm = 100000.0
    eq, dL = linear.frb_jacobian(turbo, rpm, 1)
    co = linear.film_coefficients(dL)
    load = linear.bearing_static_loads(turbo.rotor, turbo.gravity)[1]
    c = turbo.frbs[1]
    kw = dict(name="FRB 2", frb=c, run=turbo.run, options=turbo.options, drag=turbo.drag, gravity=turbo.gravity)
    dw = 1e-3 * load
    a = equilibrium.solve(params.PointMassCase(shaft=params.PointMassShaft(load / turbo.gravity), **kw), rpm)
    b = equilibrium.solve(params.PointMassCase(shaft=params.PointMassShaft((load + dw) / turbo.gravity), **kw), rpm)
    rel = lambda e: np.subtract(e.shaft_position_m, e.ring_position_m)
    for film, moved in (("inner", rel(b) - rel(a)), ("outer", np.subtract(b.ring_position_m, a.ring_position_m))):
        K = np.array([[co[film]["kxx"], co[film]["kxy"]], [co[film]["kyx"], co[film]["kyy"]]])
        predicted = np.linalg.solve(K, [dw, 0.0])
        assert np.linalg.norm(moved - predicted) <= 1e-2 * np.linalg.norm(predicted), film


def test_the_campbell_diagram_of_the_turbocharger_flags_overdamped_modes_and_expands_shapes(turbo):
    cb = linear.campbell(turbo, np.linspace(20000.0, 200000.0, 4))
    assert cb["f_max_hz"] == pytest.approx(1.25 * 200000.0 / 60)
    over = [b for b in cb["branches"] if np.any(b["overdamped"])]
    assert over and all(np.nanmax(b["zeta"][b["overdamped"]]) >= linear.OVERDAMPED_ZETA for b in over)
    for b in cb["branches"]:
        ok = np.isfinite(b["freq_hz"])
        assert np.all(b["freq_hz"][ok] <= cb["f_max_hz"])
        z = b["zeta"][ok]
        assert b["log_dec"][ok] == pytest.approx(2 * np.pi * z / np.sqrt(1 - z * z))
    lin, _ = linear.linearised(turbo, 100000.0)
    _, _, _, v = lin.modes(100000.0 * params.RPM)
    shapes = linear.physical_shapes(turbo, v)
    assert shapes.shape[0] == len(turbo.rotor.physical_dof()) + 4  # every node's DOF, then the rings
    assert np.count_nonzero(np.abs(shapes[:-4, 0]) > 1e-12 * np.abs(shapes[:, 0]).max()) > 20


def test_the_ross_form_carries_every_coefficient_over_speed(turbo):
    co = linear.bearing_coefficients(turbo, [50000.0, 100000.0])
    d = linear.to_ross(co, k=1, film="outer")
    assert set(d) == set(linear.COEFFICIENTS) | {"frequency"}
    assert d["frequency"] == pytest.approx([50000.0 * params.RPM, 100000.0 * params.RPM])
    assert d["kxy"] == pytest.approx(co["frbs"][1]["outer"]["kxy"].tolist())


def test_at_0_rpm_the_films_are_squeeze_film_dampers_about_the_centre(turbo):
    """No load capacity at rest: zero stiffness, and the squeeze damping of a full film about the centre on each
    axis (R the film's mean radius), no cross-coupling. The turbocharger's finite-length films against the
    closed form of the centred finite film: with h = C the Reynolds equation C^3 (p_tt / R^2 + p_zz) = 12 mu v cos t
    is solved by p = P(z) cos t, P = -(12 mu v R^2 / C^3) (1 - cosh(z / R) / cosh(L / 2R)), so
    c = 12 pi mu R^3 / C^3 (L - 2 R tanh(L / 2R)); its short limit (L / R -> 0), pi mu R L^3 / C^3, against the
    same rotor with short films."""
    short = rotor_case.build(load_case("turbocharger", ["film_model=short"]))
    for case, damping in (
        (turbo, lambda mu, R, L, C: 12 * math.pi * mu * R**3 / C**3 * (L - 2 * R * math.tanh(L / (2 * R)))),
        (short, lambda mu, R, L, C: math.pi * mu * R * L**3 / C**3),
    ):
        eq, dL = linear.frb_jacobian(case, 0.0, 0)
        assert eq is None
        co = linear.film_coefficients(dL)
        g = case.frbs[0].geometry
        for film, (mu, R, L, C) in (
            ("inner", (g.mu_inner, g.R_shaft + g.C_inner / 2, g.L_inner, g.C_inner)),
            ("outer", (g.mu_outer, g.R_ring_outer + g.C_outer / 2, g.L_outer, g.C_outer)),
        ):
            c = damping(mu, R, L, C)
            assert co[film]["cxx"] == pytest.approx(c, rel=2e-3) and co[film]["cyy"] == pytest.approx(c, rel=2e-3)
            assert all(abs(co[film][k]) <= 1e-9 * c for k in ("kxx", "kxy", "kyx", "kyy", "cxy", "cyx"))
    assert turbo.options.film_model == "finite" and short.options.film_model == "short"
    # the rigid-body modes have no stiffness at rest; the squeeze dampers (c w ~ 1e7 N/m at 1 kHz, far
    # stiffer than the shaft) nearly pin the journals, so the 0 RPM point's lowest mode sits by the
    # rigid-bearing (pinned at the journals) first bending frequency
    pinned = rotor_case.assemble(turbo.spec, rigid_bearings=True).modes(0.0)[0].min()
    cb = linear.campbell(turbo, [0.0, 50000.0], f_max_hz=1.5 * pinned)
    at0 = [b["freq_hz"][0] for b in cb["branches"] if np.isfinite(b["freq_hz"][0])]
    assert at0 and min(at0) == pytest.approx(pinned, rel=0.02)
