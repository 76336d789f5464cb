"""The analytic film Jacobian (chain rule through the table's B-spline derivatives) against
central differences of the film outputs, for every formulation option."""

import numpy as np
import pytest

from frbfast.film import dispatch, tables
from frbfast.film.packing import pack_film
from frbfast.params import ATM, FilmOptions

LOAD_ROWS = (dispatch.O_FX, dispatch.O_FY, dispatch.O_DX, dispatch.O_DY, dispatch.O_TIN, dispatch.O_TOUT)


@pytest.fixture(scope="module")
def table():
    return tables.load()


def _states(n, seed):
    """(dx, dy, vx, vy, w_inner, w_outer) of a 30 um film: eps in [0.05, 0.95], any velocity
    direction, squeeze velocities from 1e-4 to 1 of the wedge term, speeds 500-20,000 rad/s."""
    rng = np.random.default_rng(seed)
    C = 30e-6
    eps = rng.uniform(0.05, 0.95, n)
    phi = rng.uniform(-np.pi, np.pi, n)
    w_in = rng.uniform(500.0, 20000.0, n)
    w_out = rng.uniform(0.0, 0.5, n) * w_in
    vmag = C * w_in * 10.0 ** rng.uniform(-4.0, 0.0, n)
    vang = rng.uniform(-np.pi, np.pi, n)
    return np.column_stack(
        [eps * C * np.cos(phi), eps * C * np.sin(phi), vmag * np.cos(vang), vmag * np.sin(vang), w_in, w_out]
    ), C


def _steps(fp, q):
    """Central-difference steps and input scales: positions change eps by 1e-6 and the
    squeeze-wedge velocity u by 1e-5 of itself at most, velocities and speeds u likewise."""
    C = fp[dispatch.P_C]
    wbar = dispatch.wedge_speed(q[4], q[5], int(fp[dispatch.P_WEDGE]))
    Vc = np.hypot(q[2] + q[1] * wbar, q[3] - q[0] * wbar)
    e = np.hypot(q[0], q[1])
    h_pos = min(1e-6 * C, 1e-5 * Vc / abs(wbar))
    h_w = min(1e-6 * q[4], 1e-5 * Vc / e)
    return np.array([h_pos, h_pos, 1e-5 * Vc, 1e-5 * Vc, h_w, h_w])


def _central(fp, table, q, j, h):
    qp, qm = q.copy(), q.copy()
    qp[j] += h
    qm[j] -= h
    op, om = np.empty(dispatch.N_OUT), np.empty(dispatch.N_OUT)
    dispatch.calls_for(dispatch.method_of(fp)).outputs(fp, table.meta, table.data, dispatch.FilmMotion(*qp), op)
    dispatch.calls_for(dispatch.method_of(fp)).outputs(fp, table.meta, table.data, dispatch.FilmMotion(*qm), om)
    return (op - om) / (2 * h)


@pytest.mark.parametrize(
    "options",
    [
        FilmOptions(),  # mean wedge, margin, cavitated shear
        FilmOptions(wedge="thesis", shear="full_film"),
        FilmOptions(wedge="thesis", edge_pressure=ATM, cavitation_margin=0.0),  # literal thesis, lambda = 0
    ],
    ids=["mean-margin", "thesis-fullshear", "literal"],
)
def test_film_jacobian_matches_central_differences(table, options):
    fp = pack_film(30e-6, 5e-3, 4e-3, 0.01, options, method="table")
    Q, C = _states(300, seed=3)
    out = np.empty(dispatch.N_OUT)
    base = np.empty(dispatch.N_OUT)
    d = np.zeros((dispatch.N_OUT, 6))
    bad = []
    n_spline = 0
    for q in Q:
        assert dispatch.calls_for(dispatch.method_of(fp)).jacobian(fp, table.meta, table.data, dispatch.FilmMotion(*q), out, d)
        dispatch.calls_for(dispatch.method_of(fp)).outputs(fp, table.meta, table.data, dispatch.FilmMotion(*q), base)
        # its values are the film's own (to 1e-9), or the spline's where the validity map sends the
        # film to the exact solver
        if not np.allclose(out[:6], base[:6], rtol=1e-9, atol=0.0):
            n_spline += 1
            assert np.allclose(out[:6], base[:6], rtol=1e-3, atol=0.0)
        h = _steps(fp, q)
        for j in range(6):
            dc = _central(fp, table, q, j, h[j])
            for k in LOAD_ROWS:
                # to 1e-4 of the derivative, or of the output per 1e5 steps of the input
                tol = 1e-4 * (abs(dc[k]) + abs(base[k]) / (1e5 * h[j]))
                if not abs(d[k, j] - dc[k]) <= tol:
                    bad.append((j, k, d[k, j], dc[k]))
    # a central difference may straddle the full-film onset (a kink of the derivative in lambda)
    # or a cell the validity map sends to the exact solver (the Jacobian takes the spline there)
    assert len(bad) <= 0.005 * len(Q) * 6 * len(LOAD_ROWS), (len(bad), bad[:5])
    assert n_spline <= 0.05 * len(Q)


def test_film_jacobian_declines_where_it_does_not_apply(table):
    out = np.empty(dispatch.N_OUT)
    d = np.zeros((dispatch.N_OUT, 6))
    fp = pack_film(30e-6, 5e-3, 4e-3, 0.01, FilmOptions(), method="table")
    fe = pack_film(30e-6, 5e-3, 4e-3, 0.01, FilmOptions(), method="exact")

    def declines(f, *q):
        return not dispatch.calls_for(dispatch.method_of(f)).jacobian(f, table.meta, table.data, dispatch.FilmMotion(*q), out, d)

    assert declines(fp, 0.0, 0.0, 0.0, 0.0, 1000.0, 0.0)  # centred
    assert declines(fp, 1e-5, 0.0, 0.0, 0.0, 0.0, 0.0)  # V = 0
    assert declines(fp, 29.99e-6, 0.0, 0.0, 0.0, 1e3, 0.0)  # eps > top
    assert declines(fe, 1e-5, 0.0, 0.0, 0.0, 1e3, 0.0)  # not a table
    assert not d.any()


def test_film_state_angles_and_their_cosines():
    """film_state's cos/sin of phi and alpha are those of the angles, phi that of the displacement
    and alpha the wrapped difference of the velocity's and the displacement's directions (module
    docstring of frbfast.film.dispatch)."""
    from frbfast.film import shape

    q, C = _states(500, 7)
    for dx, dy, vx, vy, w_in, w_out in q:
        wbar = dispatch.wedge_speed(w_in, w_out, dispatch.WEDGE_MEAN)
        eps, cph, sph, V, alpha, ca, sa = dispatch.film_state(C, dx, dy, vx, vy, wbar)
        phi = np.arctan2(dy, dx)
        ux, uy = (vx + dy * wbar) / C, (vy - dx * wbar) / C
        assert eps == pytest.approx(np.hypot(dx, dy) / C, rel=1e-15)
        assert V == pytest.approx(np.hypot(ux, uy), rel=1e-15)
        assert (cph, sph) == pytest.approx((np.cos(phi), np.sin(phi)), abs=1e-15)
        ref = shape.wrap_angle(np.arctan2(uy, ux) - phi)
        assert abs(shape.wrap_angle(alpha - ref)) < 1e-13
        assert (ca, sa) == pytest.approx((np.cos(alpha), np.sin(alpha)), abs=1e-14)
    # the centred film and the film at rest: phi = 0, alpha = 0
    assert dispatch.film_state(C, 0.0, 0.0, 1e-3, 0.0, 100.0)[1:3] == (1.0, 0.0)
    assert dispatch.film_state(C, 1e-6, 0.0, 0.0, 0.0, 0.0)[4:] == (0.0, 1.0, 0.0)


@pytest.mark.parametrize(
    "options", [FilmOptions(), FilmOptions(wedge="thesis", shear="full_film")], ids=["mean-margin", "thesis-fullshear"]
)
def test_film_loads_are_film_outputs_without_the_pressures(table, options):
    """The right-hand side's film_loads gives the same load outputs as film_outputs, bit for bit
    (the same arithmetic; only the peak-pressure look-up is skipped), and NaN pressures."""
    fp = pack_film(30e-6, 5e-3, 4e-3, 0.01, options, method="table")
    q, _ = _states(300, 11)
    full, loads = np.empty(dispatch.N_OUT), np.empty(dispatch.N_OUT)
    for qi in q:
        dispatch.calls_for(dispatch.method_of(fp)).outputs(fp, table.meta, table.data, dispatch.FilmMotion(*qi), full)
        dispatch.calls_for(dispatch.method_of(fp)).loads(fp, table.meta, table.data, dispatch.FilmMotion(*qi), loads)
        assert np.array_equal(full[list(LOAD_ROWS)], loads[list(LOAD_ROWS)])
        assert np.isfinite(full[dispatch.O_PMAX]) and np.isnan(loads[dispatch.O_PMAX]) and np.isnan(loads[dispatch.O_PMIN])
