"""The tables' interpolant (frbfast.film.splines): uniform cubic B-splines with not-a-knot ends.

Truth: a not-a-knot cubic spline reproduces every cubic polynomial exactly (it is one cubic over the
first two and the last two cells, and a cubic is a spline); node values and coefficients are each
other's inverse; scipy's own not-a-knot spline (scipy.interpolate.CubicSpline) as a second method.
"""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from frbfast.film import splines


@pytest.mark.parametrize("n", [4, 5, 11])
def test_cubics_come_back_exactly(n):
    p = lambda x: 1.5 - 2.0 * x + 0.3 * x**2 - 0.05 * x**3
    nodes = p(np.arange(n, dtype=float))
    for x in np.linspace(0.0, n - 1.0, 23):
        assert splines.node_weights(x, n) @ nodes == pytest.approx(p(x), rel=1e-12, abs=1e-12)


def test_node_weights_against_scipy_and_at_the_nodes():
    rng = np.random.default_rng(3)
    n = 7
    y = rng.normal(size=n)
    ref = CubicSpline(np.arange(n), y, bc_type="not-a-knot")
    for x in rng.uniform(0.0, n - 1.0, 20):
        assert splines.node_weights(x, n) @ y == pytest.approx(float(ref(x)), rel=1e-12, abs=1e-12)
    for j in range(n):
        assert np.allclose(splines.node_weights(float(j), n), np.eye(n)[j], atol=1e-14)


def test_coefficients_and_node_values_are_inverse():
    rng = np.random.default_rng(4)
    v = rng.normal(size=(5, 6, 4, 2))
    c = splines.coefficients(v, axes=(0, 1, 2))
    assert c.shape == (7, 8, 6, 2)
    assert np.allclose(splines.node_values(c, axes=(0, 1, 2)), v, atol=1e-13)
