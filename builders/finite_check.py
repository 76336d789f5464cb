"""The finite table against its own solver (:mod:`frbfast.builders.finite_tables` builds it): the solver's
integrals as the table's nodes hold them (:func:`reference`), the table's at the same state
(:func:`table_at`), the relative errors at random states (:func:`check`, what ``frbfast build-tables
--film-model finite --check`` and ``python -m benchmarks finite`` report) or at given ones
(:func:`check_states`), and their percentiles, each with the interval that holds the population's
(:func:`percentiles`).
"""

from __future__ import annotations

import math

import numpy as np

from frbfast.film.finite_format import FiniteGrid

from frbfast.builders.finite_tables import finite_integrals, progress_bar


def reference(eps, alpha, lam, length_ratio, grid: FiniteGrid):
    """The finite solver's integrals as the table's nodes hold them: forces and peak Richardson-
    extrapolated from the builder's solver grid and its half, J and K from the solver grid.
    Returns (G_n, G_t, J, K_n, K_t, peak)."""
    from frbfast.builders import reynolds

    sc = reynolds.solve(eps, alpha, lam, length_ratio, reynolds.Grid(grid.n_psi // 2, grid.n_zeta // 2))
    sf = reynolds.solve(eps, alpha, lam, length_ratio, reynolds.Grid(grid.n_psi, grid.n_zeta), warm=sc)
    g, J, K, peak, _ = finite_integrals(sf, sc)
    return np.array([g.real, g.imag, J, K.real, K.imag, peak])


def _check_one(args):
    """Table (at a state as :func:`table_at` takes it) and reference at one state (worker): relative
    errors of force vector, J, drag vector and peak, and the drag vector's error relative to J (the scale
    of the film's shear: abs(K) <= J, and K passes through zero where J does not)."""
    path, ld, eps, alpha, x, by_v = args
    from frbfast.film import finite_tables

    table = finite_tables.load(path)
    lam, I, gmin_f = table_at(table, ld, eps, alpha, x, by_v)
    ref = reference(eps, alpha, lam, ld, table.grid)
    e_force = math.hypot(I[0] - ref[0], I[1] - ref[1]) / math.hypot(ref[0], ref[1])
    e_j = abs(I[2] - ref[2]) / abs(ref[2])
    d_drag = math.hypot(I[3] - ref[3], I[4] - ref[4])
    e_peak = abs(-gmin_f - ref[5]) / abs(ref[5])
    return e_force, e_j, d_drag / math.hypot(ref[3], ref[4]), e_peak, d_drag / abs(ref[2])


def table_at(table, ld, eps, alpha, x, by_v):
    """(lambda, the integrals, the lowest g) of the table at one state, given by v = sqrt(lambda / lambda*_f)
    (``by_v``, lambda*_f the table's onset; v >= 1 a full film) or by lambda itself."""
    from frbfast.film import finite_tables

    sec = table.section(ld)
    lam = (x * x * onset(sec, eps, alpha) if x < 1.0 else math.inf) if by_v else x
    return (lam, *finite_tables.integrals_at(sec, eps, alpha, lam))


def onset(sec, eps, alpha):
    """lambda*_f of the table at (eps, alpha) (the aux spline), to place random states in v."""
    from frbfast.film import finite_kernel

    return finite_kernel.integrals(
        sec, 0, eps, alpha, math.cos(alpha), math.sin(alpha), 0.0, np.zeros(5), np.zeros((5, 3)), False, -1.0
    )[0]


def check(path, n=200, seed=0, length_ratios=None, scheduler=None, n_workers=2, progress=False):
    """The table at ``path`` against the finite solver at n random states: eps = cos(theta) with theta
    uniform (eps <= the table's eps_top), alpha uniform in (-pi, pi], v = sqrt(lambda / lambda*_f)
    uniform on [0, 1.1] (a tenth of them full films), L/D uniform over the table's range (or drawn
    from ``length_ratios``). Returns a dict of arrays: the states, the four relative errors and the drag's
    error relative to J (``drag_of_J``)."""
    from frbfast.film import finite_tables

    table = finite_tables.load(path)
    g = table.grid
    rng = np.random.default_rng(seed)
    th = rng.uniform(math.acos(g.eps_top), 0.5 * math.pi, n)
    states = np.column_stack(
        [
            rng.choice(length_ratios, n) if length_ratios is not None else rng.uniform(g.ld_min, g.ld_max, n),
            np.cos(th),
            rng.uniform(-math.pi, math.pi, n),
            rng.uniform(0.0, 1.1, n),
        ]
    )
    e = _errors(path, states, True, scheduler, n_workers, progress)
    return {
        "length_ratio": states[:, 0],
        "eps": states[:, 1],
        "alpha": states[:, 2],
        "v": states[:, 3],
        "force": e[:, 0],
        "J": e[:, 1],
        "drag": e[:, 2],
        "peak": e[:, 3],
        "drag_of_J": e[:, 4],
    }


def percentiles(errors, confidence=0.95):
    """The median, 99th and 99.9th percentiles and the largest of a sample of relative errors, and for
    each percentile the interval that holds the population's with probability >= ``confidence``, free of
    any assumption on the errors' distribution: the number of sample errors below the population's
    q-quantile is binomial (n, q), so [x_(r), x_(s)] (order statistics, 1-based) with r and s - 1 the
    binomial's (1 -+ confidence) / 2 quantiles holds it. ``None`` for an end the sample cannot bound
    (s > n: a thousand samples cannot bound the 99.9th percentile from above). Keys p50, p99, p99.9,
    max, and p50_interval, p99_interval, p99.9_interval as [low, high]."""
    from scipy.stats import binom

    e = np.sort(np.asarray(errors, dtype=float))
    n = e.size
    out = {}
    for name, q in (("p50", 0.5), ("p99", 0.99), ("p99.9", 0.999)):
        out[name] = float(np.percentile(e, 100.0 * q))
        r = int(binom.ppf(0.5 * (1.0 - confidence), n, q))
        s = int(binom.ppf(0.5 * (1.0 + confidence), n, q)) + 1
        out[name + "_interval"] = [float(e[r - 1]) if r >= 1 else None, float(e[s - 1]) if s <= n else None]
    out["max"] = float(e[-1])
    return out


def with_interval(summary, key, digits=1):
    """A percentile of :func:`percentiles` with its interval, '1.1e-03 [9.3e-04, 1.5e-03]' ('-' for an end
    the sample cannot bound)."""
    ends = ["-" if x is None else f"{x:.1e}" for x in summary[key + "_interval"]]
    return f"{summary[key]:.{digits}e} [{ends[0]}, {ends[1]}]"


def check_states(path, states, scheduler=None, n_workers=2, progress=False):
    """The table at ``path`` against the finite solver at given states, rows (L/D, eps, alpha (rad),
    lambda) (e.g. the films' states along a run-up). Returns a dict of arrays: the four relative
    errors (force vector, J, drag vector, peak) and the drag's relative to J, in the order of the rows."""
    e = _errors(path, np.asarray(states, dtype=float), False, scheduler, n_workers, progress)
    return {"force": e[:, 0], "J": e[:, 1], "drag": e[:, 2], "peak": e[:, 3], "drag_of_J": e[:, 4]}


def _errors(path, states, by_v, scheduler, n_workers, progress):
    jobs = [(str(path), *map(float, s[:4]), by_v) for s in states]
    from frbfast import cluster

    with cluster.client(scheduler, n_workers) as client:
        futs = client.map(_check_one, jobs, pure=False)
        bar = progress_bar(len(futs), 0, progress)
        res = []
        for f in futs:
            res.append(f.result())
            if bar is not None:
                bar.update(1)
        if bar is not None:
            bar.close()
    return np.array(res)
