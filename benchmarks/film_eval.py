"""Film evaluation cost (ns per call in a compiled loop) and table accuracy.

Every method evaluates the same five integrals plus the onset and peak factors, on the same
states, in one process: the tables (values only, and values with derivatives), the exact
solver (closed form at lambda = 0; quadrature in the Sommerfeld angle for lambda > 0) and the
thesis's rectangle rule. Two state sets: a smooth trajectory (consecutive states close
together, as an integrator visits them) and independent random states (cache-cold).
"""

import time

import numpy as np
from numba import njit

from frbfast.film import exact, rectangle, table_kernel, tables


@njit(cache=True)
def _loop_table(meta, data, eps, alpha, lam, grad):
    out = np.empty(5)
    d = np.empty((5, 3))
    acc = 0.0
    for i in range(eps.size):
        g1, g2, _ = table_kernel.integrals_grad(meta, data, eps[i], alpha[i], lam[i], out, d, grad)
        acc += out[0] + out[2] + g1 + g2
    return acc


@njit(cache=True)
def _loop_exact(eps, alpha, lam):
    out = np.empty(5)
    acc = 0.0
    for i in range(eps.size):
        g1, g2 = exact.integrals(eps[i], alpha[i], lam[i], out)
        acc += out[0] + out[2] + g1 + g2
    return acc


@njit(cache=True)
def _loop_rect(eps, alpha, lam, n):
    out = np.empty(5)
    acc = 0.0
    for i in range(eps.size):
        g1, g2 = rectangle.integrals(eps[i], alpha[i], lam[i], 0.0, n, out)
        acc += out[0] + out[2] + g1 + g2
    return acc


@njit(cache=True)
def _spline_cells(meta, data, eps, alpha, u):
    """True where the table's spline serves (not the exact-solver fallback of the validity map)."""
    m = np.empty(eps.size, dtype=np.bool_)
    for i in range(eps.size):
        m[i] = (
            eps[i] <= meta[table_kernel.M_EPSTOP]
            and 0.0 < u[i] < 1.0
            and not table_kernel.flagged(meta, data, np.arccos(eps[i]), abs(alpha[i]), u[i])
        )
    return m


def trajectory_states(n, seed=0):
    """A smooth path: eps 0.2..0.8, alpha sweeping the circle, u = lambda/lambda* 1e-6..1e-2."""
    s = np.linspace(0.0, 1.0, n)
    eps = 0.5 + 0.3 * np.sin(40 * s)
    alpha = np.pi * np.sin(77 * s + seed)
    u = 10.0 ** (-4 + 2 * np.sin(13 * s))
    return eps, alpha, u


def _timed(fn, *args, reps):
    fn(*[a[:8] if isinstance(a, np.ndarray) else a for a in args])  # compile / warm
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn(*args)
        times.append(time.perf_counter() - t0)
    return np.array(times)


def run(quick=False):
    table = tables.load()
    n = 4_000 if quick else 200_000  # --quick: the harness, not the figures
    n_exact = 400 if quick else 20_000
    reps = 3 if quick else 7
    rows = []
    for label, (eps, alpha, u) in (
        ("trajectory", trajectory_states(n)),
        ("random", tables.sample_states(n, seed=5, eps_max=0.99)),
    ):
        _, gmax, _ = exact.integrals_batch(eps[:n], alpha[:n], np.zeros(n))
        for lam_label, lam in (("lambda>0", u * gmax), ("lambda=0", np.zeros(n))):
            ref, _, _ = exact.integrals_batch(eps[:n_exact], alpha[:n_exact], lam[:n_exact])
            cases = [
                ("table", _loop_table, (table.meta, table.data, eps, alpha, lam, False), n),
                ("table + derivatives", _loop_table, (table.meta, table.data, eps, alpha, lam, True), n),
                ("exact", _loop_exact, (eps[:n_exact], alpha[:n_exact], lam[:n_exact]), n_exact),
                ("rectangle n=100", _loop_rect, (eps, alpha, lam, 100), n),
                ("rectangle n=400", _loop_rect, (eps, alpha, lam, 400), n),
            ]
            spline = None
            if lam_label == "lambda>0":
                sc = _spline_cells(table.meta, table.data, eps, alpha, u)
                spline = float(sc.mean())
                cases.insert(
                    1,
                    (
                        "table, spline cells only",
                        _loop_table,
                        (table.meta, table.data, eps[sc], alpha[sc], lam[sc], False),
                        int(sc.sum()),
                    ),
                )
            for name, fn, args, m in cases:
                t = _timed(fn, *args, reps=reps) / m * 1e9
                err = _error(name, table, eps[:n_exact], alpha[:n_exact], lam[:n_exact], ref)
                rows.append(
                    {
                        "states": label,
                        "lambda": lam_label,
                        "method": name,
                        "spline_fraction": spline,
                        "ns_median": float(np.median(t)),
                        "ns_min": float(t.min()),
                        "ns_max": float(t.max()),
                        "reps": reps,
                        "calls": m,
                        "force_err_max": err[0],
                        "J_err_max": err[1],
                    }
                )
    return {
        "film_eval": rows,
        "table_accuracy": tables.check(table, n=2_000 if quick else 100_000),
        "table": {"path": table.path, "grid": table.attrs["grid"], "bytes_in_memory": table.nbytes},
    }


def _error(name, table, eps, alpha, lam, ref):
    if name.startswith("table"):
        res = tables.batch(table, eps, alpha, lam)
    elif name == "exact":
        return 0.0, 0.0
    else:
        nr = int(name.split("=")[1])
        res = np.empty_like(ref)
        for i in range(eps.size):
            rectangle.integrals(eps[i], alpha[i], lam[i], 0.0, nr, res[i])
    ef = np.hypot(res[:, 0] - ref[:, 0], res[:, 1] - ref[:, 1]) / np.hypot(ref[:, 0], ref[:, 1])
    ej = np.abs(res[:, 2] - ref[:, 2]) / ref[:, 2]
    return float(ef.max()), float(ej.max())


def markdown(res):
    lines = [
        "## Film evaluation",
        "",
        "ns per call of the five integrals + onset and peak factors in a compiled loop (median of "
        f"{res['film_eval'][0]['reps']} repetitions, [min, max]); errors: max relative error of the "
        "force vector (G_n, G_t) and of J against the exact solver (itself checked against scipy's "
        "adaptive quadrature of p(theta, z) to 1e-10 / 1e-8 in the tests).",
        "",
        "| states | lambda | method | ns/call | [min, max] | force err max | J err max |",
        "|---|---|---|---:|---|---:|---:|",
    ]
    for r in res["film_eval"]:
        lines.append(
            f"| {r['states']} | {r['lambda']} | {r['method']} | {r['ns_median']:.0f} | "
            f"[{r['ns_min']:.0f}, {r['ns_max']:.0f}] | {r['force_err_max']:.1e} | {r['J_err_max']:.1e} |"
        )
    frac = {r["states"]: r["spline_fraction"] for r in res["film_eval"] if r.get("spline_fraction") is not None}
    if frac:
        lines += [
            "",
            "At lambda > 0 the table's spline serves "
            + " and ".join(f"{100 * v:.1f} % of the {k} states" for k, v in frac.items())
            + "; the rest go to the exact solver (cells flagged by the validity map, eps > 0.998). "
            '"spline cells only" times those alone (its error columns are the whole table\'s).',
        ]
    g = res["table"]["grid"]
    lines += [
        "",
        "## Table accuracy",
        "",
        f"Grid {g['n_theta']} x {g['n_a']} x {g['n_t']} (theta x |alpha| x w), eps_top {g['eps_top']}, "
        f"u_min {g['u_min']:g}, kappa {g['kappa']:g}, validity-map tolerance {g['flag_tol']:g}; "
        f"{res['table']['bytes_in_memory'] / 1e6:.0f} MB in memory. Relative errors against the exact solver "
        "over random states (eps uniform, alpha uniform, u half log-uniform on [1e-6, 1], half uniform); "
        "lambda = 0 is the closed form itself.",
        "",
        "```",
        tables.format_report(res["table_accuracy"]),
        "```",
    ]
    return "\n".join(lines)
