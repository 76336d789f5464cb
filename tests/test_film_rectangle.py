"""The thesis's rectangle rule converges to the exact integrals at the rate its integrand allows."""

import numpy as np
import pytest

from frbfast.film import exact, rectangle

# (eps, alpha, lambda / lambda*, component, expected order)
# lambda = 0: the pressure integrand has a kink (order 2), the shear integrand a jump (order 1);
# lambda > 0: (psi - psi0)^(3/2) and sqrt(psi - psi0) edges give orders 2.5 and 1.5.
CASES = [(0.6, 1.0, 0.0, 0, 2.0), (0.6, 1.0, 0.0, 2, 1.0), (0.9, -1.3, 0.0, 0, 2.0), (0.9, -1.3, 0.0, 2, 1.0),
         (0.6, 1.0, 0.3, 0, 2.5), (0.6, 1.0, 0.3, 2, 1.5), (0.9, -1.3, 0.3, 0, 2.5), (0.9, -1.3, 0.3, 2, 1.5)]


@pytest.mark.parametrize("eps,alpha,lr,k,order", CASES)
def test_rectangle_rule_convergence_order(eps, alpha, lr, k, order):
    gmax, _ = exact.g_extremes(eps, alpha)
    lam = lr * gmax
    ref = np.empty(5)
    exact.integrals(eps, alpha, lam, ref)
    ns = np.unique(np.round(np.logspace(1.5, 4, 40)).astype(int))
    out = np.empty(5)
    err = []
    for n in ns:
        rectangle.integrals(eps, alpha, lam, 0.1234, n, out)
        err.append(abs(out[k] - ref[k]) / abs(ref).max())
    err = np.array(err)
    envelope = np.maximum.accumulate(err[::-1])[::-1]      # the error oscillates with the grid phase
    slope = np.polyfit(np.log(ns), np.log(envelope), 1)[0]
    assert -slope == pytest.approx(order, abs=0.2)
    assert err[-1] < 1e-3
