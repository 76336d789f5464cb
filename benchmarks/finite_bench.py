"""Finite-length films: the table's accuracy, the run-up's cost, and what the short film costs in results.

- table accuracy: `frbfast.builders.finite_check.check` on random states (L/D over the table's range,
  eps <= 0.99 uniform in arccos, alpha uniform, v = sqrt(lambda / lambda*_f) uniform on [0, 1.1]) against
  the finite solver as the nodes hold it;
- the same on the states the finite `point_mass` run-up's films pass through (accepted steps drawn at
  random, each film at its own L/D);
- cost: the full `point_mass` run-up with short and with finite films, interleaved in this one process
  (3 rounds each), the wall-time ratio;
- results: the headline numbers (whirl ratios at 1 kHz, jump speeds, ring speed ratio range, maxima)
  of the `point_mass` run-up with short films, with finite films, both at rtol 1e-3 and 1e-4 (the
  tolerance study that says which digits are the physics), with the full (pressure-gradient)
  torques, and with the short films' flux-continuous profile (the Swift-Stieber film's short limit,
  by the rectangle rule at 400 and 800 points: the rule's own share of any difference); and the
  thesis's sensitivity study (each variant, short and finite).
"""

import math
import os
import tempfile
import time

import numpy as np

import frbfast.runup as ru
from frbfast.analysis import summary
from frbfast.cases import load_case
from .shear_bench import shear_at_grids


# the accuracy study's random states: ten thousand, so that the 99th percentile's 95 % interval is about
# +-10 % (a thousand states left it -20 .. +35 %: too wide to say on which side of 1e-3 it lies)
ACCURACY_SAMPLES = 10_000
EPS_BANDS = ((0.0, 0.8), (0.8, 0.9), (0.9, 0.95), (0.95, 1.0))  # the accuracy by eccentricity ratio
QUICK_T_END_S = 0.1  # --quick: the first 0.1 s of each run-up, few states (the harness, not the figures)


def _accuracy(quick, scheduler):
    from frbfast.builders import finite_check as checker
    from frbfast.film import finite_tables

    n = 4 if quick else ACCURACY_SAMPLES
    t0 = time.perf_counter()
    rep = checker.check(finite_tables.shipped_path(), n=n, seed=2026, scheduler=scheduler)
    wall = time.perf_counter() - t0
    out = {"samples": n, "wall_s": wall}
    worst = np.argsort(-np.asarray(rep["drag"]))[: 1 if quick else N_WORST_DRAG]
    out["worst_drag_states"] = [{c: float(rep[c][i]) for c in ("length_ratio", "eps", "alpha", "v", "drag")} for i in worst]
    for k in ("force", "J", "drag", "drag_of_J", "peak"):
        e = np.asarray(rep[k])
        out[k] = {
            **checker.percentiles(e),
            "worst_state": {c: float(rep[c][int(np.argmax(e))]) for c in ("length_ratio", "eps", "alpha", "v")},
        }
    # the L/D range's ends: the states in its lowest and highest fifth
    ld = np.asarray(rep["length_ratio"])
    lo, hi = float(ld.min()), float(ld.max())
    out["ends"] = []
    for a, b in ((lo, lo + 0.2 * (hi - lo)), (hi - 0.2 * (hi - lo), hi)):
        sel = (ld >= a) & (ld <= b)
        out["ends"].append(
            {
                "length_ratio": [a, b],
                "samples": int(sel.sum()),
                **{k: checker.percentiles(np.asarray(rep[k])[sel]) for k in ("force", "J", "drag")},
            }
        )
    # by eccentricity: where the errors above the median sit
    eps = np.asarray(rep["eps"])
    out["eps_bands"] = []
    for a, b in EPS_BANDS:
        sel = (eps >= a) & (eps < b)
        if sel.any():
            band = {k: checker.percentiles(np.asarray(rep[k])[sel]) for k in ("force", "J")}
            out["eps_bands"].append({"eps": [a, b], "samples": int(sel.sum()), **band})
    return out


def _visited(quick, scheduler):
    """The table against the finite solver at states the finite `point_mass` run-up's films pass
    through: n accepted steps per film drawn at random (seed 5), each film at its own L/D."""
    from frbfast.builders import finite_check as checker
    from frbfast.film import finite_tables, packing

    n = 3 if quick else 300
    case = load_case("point_mass", {"film_model": "finite"})
    with tempfile.TemporaryDirectory() as d:
        r = ru.runup(case, t_end=QUICK_T_END_S if quick else None, out=os.path.join(d, "r"), progress=False)
        films = {name: np.column_stack([r.film(name, q) for q in ("eps", "alpha_rad", "lam")]) for name in ("inner", "outer")}
        lds = packing.length_ratios(r.geometry)
    rng = np.random.default_rng(5)
    out = {"samples_per_film": n}
    per_film = []  # the inner film's states, then the outer's: checked in one call
    for f, name in ((0, "inner"), (1, "outer")):
        rows = films[name][rng.choice(films[name].shape[0], n, replace=False)]
        per_film.append(np.column_stack([np.full(n, lds[f]), rows]))
    both = checker.check_states(finite_tables.shipped_path(), np.vstack(per_film), scheduler=scheduler)
    for f, name in ((0, "inner"), (1, "outer")):
        states = per_film[f]
        rep = {k: np.asarray(v)[f * n : (f + 1) * n] for k, v in both.items()}
        out[name] = {
            "length_ratio": float(lds[f]),
            "eps_range": [float(states[:, 1].min()), float(states[:, 1].max())],
            **{
                k: {"p50": float(np.median(rep[k])), "p99": float(np.percentile(rep[k], 99)), "max": float(np.max(rep[k]))}
                for k in ("force", "J", "drag")
            },
        }
    return out


def _run(overrides, t_end, analyse=True):
    case = load_case("point_mass", overrides)
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        r = ru.runup(case, t_end=t_end, out=os.path.join(d, "r"), progress=False)
        _ = r.ring_speed_ratio
        wall = time.perf_counter() - t0
        if not analyse:
            return wall, None, r.stats
        s = summary.analyse(r, whirl_hz=(1000.0,) if t_end is None else (250.0,)).summary
    m = s["maxima"]
    w = s["whirl_ratios"][0]
    val = lambda k: m[k]["value"] if k in m and m[k] is not None else None
    return (
        wall,
        {
            "whirl_ratio_ring": w["ring_in_housing"],
            "whirl_ratio_shaft": w["shaft_in_ring"],
            "jump_speeds_rpm": list(s["jump_speeds_rpm"]),
            "ring_speed_ratio": [s["ring_speed_ratio"]["min"], s["ring_speed_ratio"]["max"]],
            "eps_s": val("eps_s"),
            "eps_r": val("eps_r"),
            "peak_pressure_inner_pa": val("peak_pressure_inner_pa"),
            "peak_pressure_outer_pa": val("peak_pressure_outer_pa"),
        },
        r.stats,
    )


def _cost(quick):
    t_end = QUICK_T_END_S if quick else None
    walls = {"short": [], "finite": []}
    stats = {}
    for label in ("short", "finite"):  # compiled (or loaded from the cache) before anything is timed
        _run({"film_model": label}, 0.01, analyse=False)
    for _ in range(1 if quick else 3):
        for label in ("short", "finite"):
            w, _, st = _run({"film_model": label}, t_end, analyse=False)
            walls[label].append(w)
            stats[label] = st
    med = {k: float(np.median(v)) for k, v in walls.items()}
    return {
        "t_end_s": t_end,
        "walls_s": walls,
        "median_s": med,
        "ratio_finite_to_short": med["finite"] / med["short"],
        "steps": {k: v["accepted"] for k, v in stats.items()},
    }


def _results(quick):
    t_end = QUICK_T_END_S if quick else None
    rows = []
    both = (1e-3,) if quick else (1e-3, 1e-4)
    fc = {"film_model": "short_flux_continuous", "film": "rectangle"}
    for label, ov, rtols in (
        ("short (thesis film, Couette torques)", {}, both),
        ("short, full torques", {"torque": "full"}, both),
        ("finite (Couette torques)", {"film_model": "finite"}, both),
        ("finite, full torques", {"film_model": "finite", "torque": "full"}, both),
        ("short, flux-continuous profile (rectangle rule, 400 points; Couette torques)", dict(fc, rectangle_points=400), both),
        (
            "short, flux-continuous profile (rectangle rule, 800 points; Couette torques)",
            dict(fc, rectangle_points=800),
            () if quick else (1e-3,),
        ),
    ):
        for rtol in rtols:
            w, s, st = _run(dict(ov, rtol=rtol, atol=1e-10 * rtol / 1e-3), t_end)
            rows.append({"label": label, "rtol": rtol, "wall_s": w, "steps": st["accepted"], **s})
    return {"t_end_s": t_end, "rows": rows}


def _sensitivity(quick):
    from frbfast.sweep import load_spec

    spec = load_spec("sensitivity")
    runs = spec.runs[:2] if quick else spec.runs
    t_end = QUICK_T_END_S if quick else None
    out = []
    for r in runs:
        row = {"name": r.name}
        for label in ("short", "finite"):
            _, s, _ = _run(dict(dict(r.overrides), film_model=label), t_end)
            row[label] = s
        out.append(row)
    return {"t_end_s": t_end, "rows": out}


# states of the shear integrals' grid study: (eps, alpha, lambda, L/D): no margin small and large eps, the
# film just past its thinnest point (cavitated at the edges, full at the mid-plane), and one with a margin
SHEAR_STATES = (
    (0.3, math.pi / 2, 0.0, 0.5),
    (0.6, math.pi / 2, 0.0, 0.667),
    (0.9, math.pi / 2, 0.0, 1.0),
    (0.6, math.pi / 2, 0.5, 0.667),
)


def _grids(quick):
    """n_psi of the three grids of the shear studies (n_zeta = n_psi / 8), each twice the last."""
    return (64, 128, 256) if quick else (256, 512, 1024)


def _shear_convergence(quick):
    """J, K_n and K_t of the finite solver at three grids (each twice the last in both directions), the
    observed order, and the tables' 256 x 32 grid against the first-order extrapolation from the two finest
    (conservative where the order observed is higher)."""
    from frbfast.builders import reynolds

    ns = _grids(quick)
    rows = []
    for st in SHEAR_STATES[:1] if quick else SHEAR_STATES:
        vals, ref = shear_at_grids(*st, ns)
        d1, d2 = vals[1] - vals[0], vals[2] - vals[1]
        with np.errstate(divide="ignore", invalid="ignore"):
            order = np.log2(np.abs(d1 / d2))
        at_table = reynolds.solve(*st, grid=reynolds.Grid(256, 32)).integrals[2:5]
        rows.append(
            {
                "state": dict(zip(("eps", "alpha", "lam", "length_ratio"), st)),
                "grids": [f"{n} x {n // 8}" for n in ns],
                "J": vals[:, 0].tolist(),
                "K_n": vals[:, 1].tolist(),
                "K_t": vals[:, 2].tolist(),
                "order": order.tolist(),
                "reference": ref.tolist(),
                "table_grid_error": ((at_table - ref) / np.abs(ref[0])).tolist(),
            }
        )
    return {"rows": rows}


N_WORST_DRAG = 8  # the check's worst drag states, solved again on finer grids


def _worst_drag_convergence(states, quick):
    """At the check's worst drag states: the finite solver's drag K = K_n + i K_t and J at three grids
    (each twice the last in both directions), the first-order extrapolation from the two finest, and the
    table's drag against the check's own reference grid (256 x 32) and against the extrapolation: whether
    the check's error there is the table's or its reference grid's."""
    from frbfast.builders import finite_check as checker
    from frbfast.film import finite_tables

    ns = _grids(quick)
    table = finite_tables.load(finite_tables.shipped_path())
    rows = []
    for st in states:
        ld, eps, alpha, v = st["length_ratio"], st["eps"], st["alpha"], st["v"]
        lam, tab, _ = checker.table_at(table, ld, eps, alpha, v, True)
        vals, ext = shear_at_grids(eps, alpha, lam, ld, ns)  # first order, as the grid study observes
        k = lambda a: complex(a[1], a[2])
        k_tab, k_ref, k_ext = complex(tab[3], tab[4]), k(vals[-1] if quick else vals[0]), k(ext)
        rows.append(
            {
                "state": st,
                "grids": [f"{n} x {n // 8}" for n in ns],
                "K_over_J": abs(k_ext) / ext[0],
                "table_vs_check_grid": abs(k_tab - k_ref) / abs(k_ref),
                "check_grid_vs_extrapolation": abs(k_ref - k_ext) / abs(k_ext),
                "table_vs_extrapolation": abs(k_tab - k_ext) / abs(k_ext),
                "table_vs_extrapolation_of_J": abs(k_tab - k_ext) / ext[0],
                "check_grid_vs_extrapolation_of_J": abs(k_ref - k_ext) / ext[0],
            }
        )
    return {"rows": rows}


def run(quick=False):
    from frbfast import cluster

    with cluster.client() as c:  # one local Dask cluster for the section's reference solves
        acc = _accuracy(quick, c.scheduler.address)
        visited = _visited(quick, c.scheduler.address)
    return {
        "accuracy": acc,
        "worst_drag": _worst_drag_convergence(acc["worst_drag_states"], quick),
        "visited": visited,
        "cost": _cost(quick),
        "results": _results(quick),
        "sensitivity": _sensitivity(quick),
        "shear_convergence": _shear_convergence(quick),
    }


def _g(v, fmt=".4f"):
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "-"
    return format(v, fmt)


def _wr(s):
    return f"{_g(s['whirl_ratio_ring'], '.3f')} / {_g(s['whirl_ratio_shaft'], '.3f')}"


def _jumps(s):
    return ", ".join(f"{x:,.0f}" for x in s["jump_speeds_rpm"]) or "none"


def _rsr(s):
    lo, hi = s["ring_speed_ratio"]
    return f"{_g(lo, '.3f')} .. {_g(hi, '.3f')}"


def markdown(res):
    from frbfast.builders import finite_check as checker

    a = res["accuracy"]
    lines = [
        "## Finite-length films",
        "",
        f"Table accuracy against the finite solver (as the nodes hold it: forces Richardson-extrapolated "
        f"from 256 x 32 and 128 x 16, shear from 256 x 32), {a['samples']} random states "
        f"(`frbfast build-tables --film-model finite --check --samples {a['samples']}`), relative errors; in "
        "brackets the interval that holds the percentile with 95 % probability, from the sample's order "
        "statistics ('-': an end this sample cannot bound):",
        "",
        "| quantity | median | 99th pct | 99.9th pct | worst | worst at (L/D, eps, alpha, v) |",
        "|---|---:|---:|---:|---:|---|",
    ]
    for k in ("force", "J", "drag", "drag_of_J", "peak"):
        if k not in a:  # (results measured before the drag was also stated relative to J)
            continue
        e = a[k]
        ws = e["worst_state"]
        p99, p999 = checker.with_interval(e, "p99"), checker.with_interval(e, "p99.9")
        lines.append(
            f"| {'drag, of J' if k == 'drag_of_J' else k} | {e['p50']:.1e} | {p99} | {p999} | {e['max']:.1e} | "
            f"{ws['length_ratio']:.3f}, {ws['eps']:.3f}, {ws['alpha']:.2f}, {ws['v']:.2f} |"
        )
    if "ends" in a:
        lines += [
            "",
            "At the ends of the table's L/D range (the states of the sample in its lowest and highest fifth):",
            "",
            "| L/D | samples | force median / 99th pct / worst | J | drag |",
            "|---|---:|---|---|---|",
        ]
        for e in a["ends"]:
            cell = lambda k: f"{e[k]['p50']:.1e} / {e[k]['p99']:.1e} / {e[k]['max']:.1e}"
            lines.append(
                f"| {e['length_ratio'][0]:.2f} .. {e['length_ratio'][1]:.2f} | {e['samples']} | "
                f"{cell('force')} | {cell('J')} | {cell('drag')} |"
            )
    if a.get("eps_bands"):
        lines += [
            "",
            "By eccentricity ratio (in brackets the 99th percentile's 95 % interval):",
            "",
            "| eps | samples | force median / 99th pct / worst | J median / 99th pct / worst |",
            "|---|---:|---|---|",
        ]
        for e in a["eps_bands"]:
            cell = lambda k: f"{e[k]['p50']:.1e} / {checker.with_interval(e[k], 'p99')} / {e[k]['max']:.1e}"
            lines.append(f"| {e['eps'][0]:.2f} .. {e['eps'][1]:.2f} | {e['samples']} | {cell('force')} | {cell('J')} |")
    if "worst_drag" in res:
        lines += [
            "",
            "The check's worst drag states, solved again on finer grids: the drag vector K there is small against "
            "the shear torque J (it turns through zero near the centre and where alpha nears pi), and the "
            "check's reference grid (256 x 32) is itself that far from converged. The table's drag against "
            "that grid (the check's error), the grid against the first-order extrapolation from the two "
            "finest of three grids, and the table against the extrapolation (relative to abs(K), and to J):",
            "",
            "| L/D, eps, alpha, v | abs(K) / J | table vs 256 x 32 | 256 x 32 vs extrapolation | table vs "
            "extrapolation | the same, of J | 256 x 32 vs extrapolation, of J |",
            "|---|---:|---:|---:|---:|---:|---:|",
        ]
        for r in res["worst_drag"]["rows"]:
            st = r["state"]
            lines.append(
                f"| {st['length_ratio']:.3f}, {st['eps']:.3f}, {st['alpha']:.2f}, {st['v']:.2f} | {r['K_over_J']:.3f} | "
                f"{r['table_vs_check_grid']:.1e} | {r['check_grid_vs_extrapolation']:.1e} | "
                f"{r['table_vs_extrapolation']:.1e} | {r['table_vs_extrapolation_of_J']:.1e} | "
                f"{r['check_grid_vs_extrapolation_of_J']:.1e} |"
            )
        g = res["worst_drag"]["rows"][0]["grids"] if res["worst_drag"]["rows"] else []
        lines += ["", f"(grids {' / '.join(g)})"]
    if "visited" in res:
        v = res["visited"]
        lines += [
            "",
            f"The same on the states the finite `point_mass` run-up's films pass through ({v['samples_per_film']} "
            "accepted steps per film at random, each film at its own L/D), relative errors:",
            "",
            "| film | L/D | eps range | force median / 99th pct / worst | J | drag |",
            "|---|---:|---|---|---|---|",
        ]
        for name in ("inner", "outer"):
            f = v[name]
            cell = lambda k: f"{f[k]['p50']:.1e} / {f[k]['p99']:.1e} / {f[k]['max']:.1e}"
            lines.append(
                f"| {name} | {f['length_ratio']:.4f} | {f['eps_range'][0]:.3f} .. {f['eps_range'][1]:.3f} | "
                f"{cell('force')} | {cell('J')} | {cell('drag')} |"
            )
    c = res["cost"]
    lines += [
        "",
        f"Cost: full `point_mass` run-up{'' if c['t_end_s'] is None else ' (%g s)' % c['t_end_s']}, "
        f"short vs finite films interleaved in one process: median {c['median_s']['short']:.2f} s vs "
        f"{c['median_s']['finite']:.2f} s, **ratio {c['ratio_finite_to_short']:.2f}** "
        f"(walls {', '.join(f'{w:.2f}' for w in c['walls_s']['short'])} / "
        f"{', '.join(f'{w:.2f}' for w in c['walls_s']['finite'])}; steps {c['steps']['short']:,} / "
        f"{c['steps']['finite']:,}).",
        "",
        "What the approximation costs: the `point_mass` run-up's headline numbers (rtol 1e-3 is the thesis's; "
        "where rtol 1e-4 moves a figure, the digits it moves are not the physics):",
        "",
        "| films | rtol | whirl ratios at 1 kHz (ring in housing / shaft in ring) | jump speeds (RPM) | "
        "ring speed ratio | max eps_s / eps_r | "
        "max peak pressure in / out (MPa) | steps |",
        "|---|---:|---|---|---|---|---|---:|",
    ]
    mpa = lambda v: "-" if v is None else f"{v / 1e6:.2f}"
    for r in res["results"]["rows"]:
        lines.append(
            f"| {r['label']} | {r['rtol']:g} | {_wr(r)} | {_jumps(r)} | {_rsr(r)} | "
            f"{_g(r['eps_s'], '.3f')} / {_g(r['eps_r'], '.3f')} | "
            f"{mpa(r['peak_pressure_inner_pa'])} / {mpa(r['peak_pressure_outer_pa'])} | {r['steps']:,} |"
        )
    lines += [
        "",
        "The thesis's sensitivity study (`point_mass`, one change at a time), short vs finite films:",
        "",
        "| variant | short: whirl ratios at 1 kHz | finite | short: jumps (RPM) | finite | short: ring speed ratio | finite |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in res["sensitivity"]["rows"]:
        s, f = r["short"], r["finite"]
        lines.append(f"| {r['name']} | {_wr(s)} | {_wr(f)} | {_jumps(s)} | {_jumps(f)} | {_rsr(s)} | {_rsr(f)} |")
    if "shear_convergence" in res:
        lines += [
            "",
            "The shear integrals' grid study at four chosen states, all at alpha = pi/2 (the finite solver, each "
            "grid twice the last; the full-film region of each psi line measured whatever its shape): J, K_n, K_t "
            "at three grids, the order observed, and the tables' 256 x 32 grid against the first-order "
            "extrapolation from the two finest (relative to J). At random states the same comparison is larger "
            '(the next section, "Finite films\' shear against finer grids"):',
            "",
            "| eps, alpha, lambda, L/D | grids | J | K_n | K_t | order (J, K_n, K_t) | 256 x 32 against the "
            "extrapolation (J, K_n, K_t) |",
            "|---|---|---|---|---|---|---|",
        ]
        for r in res["shear_convergence"]["rows"]:
            st = r["state"]
            f3 = lambda v: " / ".join(f"{x:.5f}" for x in v)
            lines.append(
                f"| {st['eps']:g}, {st['alpha']:.3f}, {st['lam']:g}, {st['length_ratio']:g} | "
                f"{' / '.join(r['grids'])} | {f3(r['J'])} | {f3(r['K_n'])} | {f3(r['K_t'])} | "
                f"{' / '.join(f'{x:.2f}' for x in r['order'])} | "
                f"{' / '.join(f'{x:+.1e}' for x in r['table_grid_error'])} |"
            )
    return "\n".join(lines)
