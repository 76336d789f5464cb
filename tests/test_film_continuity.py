"""Continuity of the film outputs as the squeeze-and-wedge speed V passes through zero."""

import math

import numpy as np

from frbfast import film
from frbfast.film import exact

C, L, R, MU = 15e-6, 4e-3, 3.0075e-3, 12e-3
GEO = dict(clearance=C, length=L, radius=R, viscosity=MU)
W_IN, W_OUT = 2000.0, 600.0
EPS, PHI = 0.6, 0.4


def _near_zero_V(delta, direction, margin):
    """A state whirling at the wedge speed plus a small velocity delta (m/s) along ``direction``."""
    wbar = 0.5 * (W_IN + W_OUT)
    dx, dy = EPS * C * math.cos(PHI), EPS * C * math.sin(PHI)
    vx = -dy * wbar + delta * math.cos(direction)
    vy = dx * wbar + delta * math.sin(direction)
    return film.evaluate(
        **GEO, dx=dx, dy=dy, vx=vx, vy=vy, w_inner=W_IN, w_outer=W_OUT, cavitation_margin=margin, torque="couette"
    )  # the shear's own torque


def test_margin_makes_every_output_continuous_at_V_zero():
    s = math.sqrt(1 - EPS**2)
    r_out = R + C / 2
    full_torque = MU * (W_IN * (R - C / 2) - W_OUT * r_out) * r_out**2 * L * 2 * math.pi / (s * C)
    zero = _near_zero_V(0.0, 0.0, 101325.0)
    assert zero.V == 0.0 and zero.fx == 0.0 and zero.fy == 0.0
    assert math.isclose(zero.torque_outer, full_torque, rel_tol=1e-13)
    for direction in (0.3, 0.3 + math.pi, -1.9):
        prev = None
        slopes = []
        for delta in (1e-3, 1e-4, 1e-5, 1e-6):
            r = _near_zero_V(delta, direction, 101325.0)
            dev = abs(r.torque_outer - full_torque) / full_torque
            slopes.append(math.hypot(r.fx, r.fy) / delta)
            if prev is not None:
                assert dev <= prev
            prev = dev
        # forces vanish linearly with V: once uncavitated, exactly the full-film stiffness
        assert math.isclose(slopes[-1], slopes[-2], rel_tol=1e-12)
        assert prev < 1e-9  # below the onset nothing cavitates: exactly the full film


def test_literal_thesis_shear_jumps_at_V_zero():
    """dp_c = 0: as V -> 0 from direction alpha the film keeps half-film shear on the side set by
    alpha; approaching from the opposite direction gives the complementary half. The jump is
    mu du R_out^2 L / C * (J(alpha) - J(alpha + pi)), with J(alpha) + J(alpha + pi) = 2 pi / s."""
    d = 0.3
    a = _near_zero_V(1e-9, d, 0.0)
    b = _near_zero_V(1e-9, d + math.pi, 0.0)
    Ja, Jb = np.empty(5), np.empty(5)
    exact.half_film(EPS, a.alpha, Ja)
    exact.half_film(EPS, b.alpha, Jb)
    k = MU * (W_IN * (R - C / 2) - W_OUT * (R + C / 2)) * (R + C / 2) ** 2 * L / C
    assert math.isclose(a.torque_outer, k * Ja[2], rel_tol=1e-12)
    assert math.isclose(b.torque_outer, k * Jb[2], rel_tol=1e-12)
    assert math.isclose(Ja[2] + Jb[2], 2 * math.pi / math.sqrt(1 - EPS**2), rel_tol=1e-13)
    jump = abs(a.torque_outer - b.torque_outer) / abs(a.torque_outer + b.torque_outer)
    assert jump > 0.05  # a finite jump, not a continuous change
    # and it does not shrink as V -> 0
    a2, b2 = _near_zero_V(1e-12, d, 0.0), _near_zero_V(1e-12, d + math.pi, 0.0)
    assert math.isclose(abs(a2.torque_outer - b2.torque_outer), abs(a.torque_outer - b.torque_outer), rel_tol=1e-6)
