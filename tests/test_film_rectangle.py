"""The thesis's rectangle rule converges to the exact integrals at the rate its integrand allows."""

import numpy as np
import pytest

from frbfast.film import exact, rectangle, shape

# (eps, alpha, lambda / lambda*, component, expected order)
# lambda = 0: the pressure integrand has a kink (order 2), the shear integrand a jump (order 1);
# lambda > 0: (psi - psi0)^(3/2) and sqrt(psi - psi0) edges give orders 2.5 and 1.5.
CASES = [
    (0.6, 1.0, 0.0, 0, 2.0),
    (0.6, 1.0, 0.0, 2, 1.0),
    (0.9, -1.3, 0.0, 0, 2.0),
    (0.9, -1.3, 0.0, 2, 1.0),
    (0.6, 1.0, 0.3, 0, 2.5),
    (0.6, 1.0, 0.3, 2, 1.5),
    (0.9, -1.3, 0.3, 0, 2.5),
    (0.9, -1.3, 0.3, 2, 1.5),
]


@pytest.mark.parametrize("eps,alpha,lr,k,order", CASES)
def test_rectangle_rule_convergence_order(eps, alpha, lr, k, order):
    gmax, _ = shape.g_extremes(eps, alpha)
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
    envelope = np.maximum.accumulate(err[::-1])[::-1]  # the error oscillates with the grid phase
    slope = np.polyfit(np.log(ns), np.log(envelope), 1)[0]
    assert -slope == pytest.approx(order, abs=0.2)
    assert err[-1] < 1e-3


# the flux-continuous profile (film_model "short_flux_continuous"): its width integral and full-film
# fraction have a slope kink where g = lambda, so the rule converges at order 2 in both, to the
# adaptive quadrature of the same closed forms (builders.reynolds.short_flux_continuous)
FC_CASES = [(0.6, 1.0, 0.3, 0), (0.6, 1.0, 0.3, 2), (0.9, -1.3, 0.3, 0), (0.9, -1.3, 0.3, 2), (0.5, 2.0, 0.05, 2)]


@pytest.mark.parametrize("eps,alpha,lr,k", FC_CASES)
def test_flux_continuous_rule_converges_at_order_two_to_its_quadrature(eps, alpha, lr, k):
    from frbfast.builders import reynolds

    gmax, _ = shape.g_extremes(eps, alpha)
    lam = lr * gmax
    ref = reynolds.short_flux_continuous(eps, alpha, lam)
    ns = np.unique(np.round(np.logspace(1.5, 4, 40)).astype(int))
    out = np.empty(5)
    err = []
    for n in ns:
        rectangle.integrals(eps, alpha, lam, 0.1234, n, out, True)
        err.append(abs(out[k] - ref[k]) / abs(ref).max())
    envelope = np.maximum.accumulate(np.array(err)[::-1])[::-1]
    assert -np.polyfit(np.log(ns), np.log(envelope), 1)[0] == pytest.approx(2.0, abs=0.15)
    assert err[-1] < 1e-7


def test_flux_continuous_profile_limits_and_difference():
    """At lambda = 0 and for a full film the two profiles are the same film (bit for bit); between,
    the flux-continuous film carries more shear (its full-film fraction sqrt(lambda / g) exceeds
    1 - sqrt(1 - lambda / g))."""
    eps, alpha = 0.7, 0.8
    gmax, _ = shape.g_extremes(eps, alpha)
    a, b = np.empty(5), np.empty(5)
    for lam in (0.0, 1.01 * gmax):
        rectangle.integrals(eps, alpha, lam, 0.3, 400, a, False)
        rectangle.integrals(eps, alpha, lam, 0.3, 400, b, True)
        assert np.array_equal(a, b)
    lam = 0.3 * gmax
    rectangle.integrals(eps, alpha, lam, 0.3, 400, a, False)
    rectangle.integrals(eps, alpha, lam, 0.3, 400, b, True)
    assert b[2] > a[2]


def test_flux_continuous_film_model_needs_the_rectangle_rule():
    from frbfast.cases import load_case
    from frbfast.film import evaluate
    from frbfast.params import ParameterError

    with pytest.raises(ParameterError, match="short_flux_continuous.*rectangle"):
        load_case("point_mass", {"film_model": "short_flux_continuous", "film": "table"})
    with pytest.raises(ParameterError, match="short_flux_continuous.*rectangle"):
        evaluate(
            clearance=30e-6,
            length=4e-3,
            radius=3e-3,
            viscosity=0.01,
            dx=1e-5,
            dy=0.0,
            w_inner=1e3,
            film_model="short_flux_continuous",
            method="table",
        )
    kw = dict(
        clearance=30e-6, length=4e-3, radius=3e-3, viscosity=0.01, dx=2e-5, dy=0.0, w_inner=1e3, method="rectangle", n_points=400
    )
    fc, clipped = evaluate(film_model="short_flux_continuous", **kw), evaluate(**kw)
    assert fc.formulation["film_model"] == "short_flux_continuous"
    assert fc.torque_inner != clipped.torque_inner and fc.fy != clipped.fy
    case = load_case("point_mass", {"film_model": "short_flux_continuous", "film": "rectangle", "rectangle_points": 400})
    assert case.run.rectangle_points == 400 and case.describe()["rectangle_points"] == 400
    from frbfast.film import dispatch
    from frbfast.models import point_mass

    _, fi, fo, _ = point_mass.pack(case)
    for fp in (fi, fo):
        assert fp[dispatch.P_NRECT] == 400 and fp[dispatch.P_METHOD] == dispatch.METHOD_RECTANGLE_FC
    with pytest.raises(ParameterError, match="rectangle_points"):
        load_case("point_mass", {"film": "rectangle", "rectangle_points": 2})
