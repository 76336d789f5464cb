"""The finite table's shear integrals (J, K_n, K_t) against finer solutions of its own solver, at random states.

The table's nodes hold the solver's J and K at the builder's grid (256 x 32); the solver places its free
boundary to first order, so the grid's own error is part of what a run-up's torques carry. At states drawn
as ``frbfast build-tables --film-model finite --check`` draws them (L/D, theta = acos(eps) and alpha uniform,
v = sqrt(lambda / lambda*_f) uniform on [0, 1.1]), the solver at three grids, each twice the last in both
directions (n_zeta = n_psi / 8), gives: the builder's grid against the finest, against the first-order
extrapolation from the two finest (fine + (fine - middle): conservative where the order observed is
higher), and the table itself against that extrapolation; all relative to J (K passes through zero).
--quick: two states on the grids 32 x 4 .. 128 x 16.
"""

import math

import numpy as np

N_STATES = 32
SEED = 11
BUILDER_GRID = 0  # the first of the three grids is the builder's (256 x 32)


def _grids(quick):
    return (32, 64, 128) if quick else (256, 512, 1024)


def _states(n, seed):
    """(L/D, eps, alpha, v) rows drawn as the finite table's check draws them."""
    from frbfast.film import finite_tables

    g = finite_tables.load(finite_tables.shipped_path()).grid
    rng = np.random.default_rng(seed)
    th = rng.uniform(math.acos(g.eps_top), 0.5 * math.pi, n)
    ld, alpha, v = rng.uniform(g.ld_min, g.ld_max, n), rng.uniform(-math.pi, math.pi, n), rng.uniform(0.0, 1.1, n)
    return np.column_stack([ld, np.cos(th), alpha, v])


def extrapolated(vals):
    """The first-order extrapolation of rows at three grids, each twice the last, from the two finest:
    fine + (fine - middle)."""
    v = np.asarray(vals)
    return v[2] + (v[2] - v[1])


def shear_at_grids(eps, alpha, lam, length_ratio, ns):
    """(J, K_n, K_t) of the finite solver at the grids n x n/8 for n in ns (rows), and their
    :func:`extrapolated` value."""
    from frbfast.builders import reynolds

    vals = np.array([reynolds.solve(eps, alpha, lam, length_ratio, grid=reynolds.Grid(n, n // 8)).integrals[2:5] for n in ns])
    return vals, extrapolated(vals)


def _one(args):
    """The table's (J, K_n, K_t) and the solver's at the grids ns, at one state (a Dask task)."""
    ld, eps, alpha, v, ns = args
    from frbfast.builders import finite_check
    from frbfast.film import finite_tables

    lam, I, _ = finite_check.table_at(finite_tables.load(finite_tables.shipped_path()), ld, eps, alpha, v, True)
    return lam, list(map(float, I[2:5])), shear_at_grids(eps, alpha, lam, ld, ns)[0].tolist()


def _errors(table, vals):
    """Relative to J: the builder's grid against the finest and against the extrapolation, the table against
    the extrapolation (each the largest over J, K_n, K_t), and the observed order of J."""
    v = np.asarray(vals)
    ext = extrapolated(v)
    scale = abs(ext[0])
    with np.errstate(divide="ignore", invalid="ignore"):
        order = float(np.log2(abs((v[1, 0] - v[0, 0]) / (v[2, 0] - v[1, 0]))))
    return {
        "grid_vs_finest": float(np.max(np.abs(v[BUILDER_GRID] - v[2])) / scale),
        "grid_vs_extrapolation": float(np.max(np.abs(v[BUILDER_GRID] - ext)) / scale),
        "J_grid_vs_extrapolation": float((v[BUILDER_GRID, 0] - ext[0]) / scale),
        "table_vs_extrapolation": float(np.max(np.abs(np.asarray(table) - ext)) / scale),
        "order_J": order if math.isfinite(order) else None,
    }


def run(quick=False):
    from frbfast import cluster

    ns = _grids(quick)
    states = _states(2 if quick else N_STATES, SEED)
    with cluster.client() as c:
        res = c.gather(c.map(_one, [(*map(float, s), ns) for s in states], pure=False))
    rows = []
    for s, (lam, table, vals) in zip(states, res):
        st = dict(zip(("length_ratio", "eps", "alpha", "v"), map(float, s)), lam=lam)
        rows.append({"state": st, "J": [x[0] for x in vals], "table": table, **_errors(table, vals)})
    return {"grids": [f"{n} x {n // 8}" for n in ns], "seed": SEED, "rows": rows}


def _is_builders(grid):
    """Whether ``grid`` ("n_psi x n_zeta") is the finite tables' solver grid (the full study's coarsest)."""
    from frbfast.film.finite_format import FiniteGrid

    g = FiniteGrid()
    return grid == f"{g.n_psi} x {g.n_zeta}"


def _dist(x):
    x = np.asarray(x, dtype=float)
    return f"{np.median(x):.1e} | {np.percentile(x, 90):.1e} | {x.max():.1e} | {np.mean(x > 1e-3):.0%} | {np.mean(x > 5e-3):.0%}"


def markdown(res):
    rows = res["rows"]
    g = res["grids"]
    builders = _is_builders(g[0])
    coarse_grid = "builder's grid" if builders else f"{g[0]} grid"
    coarse = "the " + coarse_grid
    tag = " (the builder's grid)" if builders else ""
    subject = "The builder's J" if builders else f"The {g[0]} grid's J"
    low = [r["J_grid_vs_extrapolation"] for r in rows]
    orders = [r["order_J"] for r in rows if r["order_J"] is not None]
    lines = [
        "## Finite films' shear against finer grids",
        "",
        f"The finite table's shear integrals (J, K_n, K_t) at {len(rows)} random states (drawn as the table's "
        f"check draws them, seed {res['seed']}) against its own solver at {g[0]}{tag}, {g[1]} and "
        f"{g[2]}: the largest of the three integrals' errors, relative to J (K passes through zero), and the "
        "share of states above 1e-3 and 5e-3. The extrapolation is first order from the two finest grids (fine + "
        "(fine - middle)), conservative where the order observed is higher:",
        "",
        "| against | median | 90th pct | worst | > 1e-3 | > 5e-3 |",
        "|---|---:|---:|---:|---:|---:|",
        f"| {coarse} against {g[2]} | {_dist([r['grid_vs_finest'] for r in rows])} |",
        f"| {coarse} against the extrapolation | {_dist([r['grid_vs_extrapolation'] for r in rows])} |",
        f"| the table against the extrapolation | {_dist([r['table_vs_extrapolation'] for r in rows])} |",
        "",
        f"{subject} lies below the extrapolation at {sum(x < 0 for x in low)} of {len(rows)} states (median "
        f"{np.median(low):+.1e} of J); the order J converges at, from the three grids: median "
        f"{np.median(orders):.2f}, from {min(orders):.2f} to {max(orders):.2f}. The five states where the "
        f"{coarse_grid} is furthest from the extrapolation:",
        "",
        f"| L/D, eps, alpha, v | lambda | J at {g[0]} / {g[1]} / {g[2]} | grid vs extrapolation | table vs extrapolation |",
        "|---|---:|---|---:|---:|",
    ]
    for r in sorted(rows, key=lambda r: -r["grid_vs_extrapolation"])[:5]:
        s = r["state"]
        lam = "inf" if not math.isfinite(s["lam"]) else f"{s['lam']:.3g}"
        lines.append(
            f"| {s['length_ratio']:.3f}, {s['eps']:.4f}, {s['alpha']:.2f}, {s['v']:.2f} | {lam} | "
            + " / ".join(f"{x:.5f}" for x in r["J"])
            + f" | {r['grid_vs_extrapolation']:.1e} | {r['table_vs_extrapolation']:.1e} |"
        )
    return "\n".join(lines)
