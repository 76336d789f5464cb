"""Run-up cost: the full point-mass run-up, the same physics five ways, scaling.

The full run-up runs with both Newton iterations of the integrator (``runup(newton=...)``: the
default "auto" is full Newton for the point mass with tables), and so does frbfast with tables in
the windows below.

"Five ways": frbfast with tables, frbfast with the exact film, and scipy's solve_ivp (LSODA, BDF,
Radau) on the same compiled right-hand side (frbfast.models.point_mass's right-hand side with the tables:
what a careful Python user would write today), all at the thesis tolerances (rtol 1e-3, atol
1e-10), on two windows of the thesis run-up started from the same state:

    whirl window   57,500 -> 62,500 RPM (0.2 s): ring speed ratio curve, whirl ratios at 1 kHz
    jump window   134,000 -> 142,000 RPM (0.32 s): ring speed ratio curve, jump speed

Accuracy of each against a tight reference of the same window (frbfast, exact films, rtol 1e-6):
the largest difference of the ring speed ratio curve (sampled every 1e-5 s), of the whirl ratios
at 1 kHz and of the jump speed, from the same waterfall analysis (t_block 0.05 s, every 500 RPM).
"""

import json
import os
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

import frbfast.runup as ru
from frbfast.analysis import summary
from frbfast.cases import load_case
from frbfast.integrate import radau as R
from frbfast.models import point_mass
from frbfast.film import dispatch
from frbfast.models import beam_case, contract, registry
from frbfast.sweep import primary_jump

RATE_RPM_S = 25000.0
WINDOWS = {"whirl": (57500.0, 62500.0), "jump": (134000.0, 142000.0)}
DT_OUT = 1e-5
D_RPM = 500.0
QUICK_T_END_S = 0.2  # --quick: the first 0.2 s of the whole run-ups (the harness, not the figures)
QUICK_WINDOW_S = 0.005  # --quick: the length of the five ways' windows and of the state-count scaling runs


def _reps(fn, n):
    walls, out = [], None
    for _ in range(n):
        t0 = time.perf_counter()
        out = fn()
        walls.append(time.perf_counter() - t0)
    return walls, out


def _spread(walls):
    return {
        "wall_s": walls,
        "wall_median_s": float(np.median(walls)),
        "wall_min_s": float(min(walls)),
        "wall_max_s": float(max(walls)),
    }


# ------------------------------------------------------------------------------ full run-up


def _full(quick):
    res = {}
    runs = (
        ("margin cavitation", "margin", "auto", 1 if quick else 3),
        ('margin cavitation, newton="simplified"', "margin", "simplified", 1 if quick else 3),
        ("literal_thesis cavitation", "literal_thesis", "auto", 1),
        ('literal_thesis cavitation, newton="full"', "literal_thesis", "full", 1),
    )
    for label, cav, newton, reps in runs:
        case = load_case("point_mass", {"cavitation_margin": 0.0 if cav == "literal_thesis" else 101325.0})
        t_end = QUICK_T_END_S if quick else case.run.duration
        stats = {}

        def one():
            with tempfile.TemporaryDirectory() as d:
                r = ru.runup(case, t_end=t_end, out=os.path.join(d, "r"), progress=False, newton=newton)
                stats.update(r.stats)
                rsr = r.ring_speed_ratio  # what a user looks at first: part of the timing
                return float(r.shaft_speed_rpm[-1]), len(rsr)

        ru.compile_for(case)  # compiled (or loaded) before the timing: no compile in the walls
        walls, (rpm_end, n_out) = _reps(one, reps)
        res[label] = dict(_spread(walls), t_end_s=t_end, rpm_end=rpm_end, outputs=n_out, stats=dict(stats))
    return res


# ------------------------------------------------------------------------------ tolerance study


def _tolerance(quick):
    """The default run-up at rtol 1e-3, 1e-4, 1e-5 (atol scaled alike): the headline numbers a
    user reads (maxima of the film outputs at the accepted steps, jump speeds, whirl ratios at
    1 kHz, ring speed ratio range) and the wall time; then the Newton tolerance of full Newton,
    the default against the old 0.03, interleaved in this one process (A/B, 3 rounds)."""
    from frbfast.analysis import summary

    t_end = 1.0 if quick else None
    rows = []
    for rtol in (1e-3, 1e-4) if quick else (1e-3, 1e-4, 1e-5):
        case = load_case("point_mass", {"rtol": rtol, "atol": 1e-10 * rtol / 1e-3})
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            r = ru.runup(case, t_end=t_end, out=os.path.join(d, "r"), progress=False)
            wall = time.perf_counter() - t0
            s = summary.analyse(r, whirl_hz=(1000.0,) if not quick else (250.0,)).summary
        m = s["maxima"]
        rows.append(
            {
                "rtol": rtol,
                "wall_s": wall,
                "steps": r.stats["accepted"],
                "peak_pressure_inner_pa": m["peak_pressure_inner_pa"],
                "force_inner_n": m["force_inner_n"],
                "peak_pressure_outer_pa": m["peak_pressure_outer_pa"],
                "force_outer_n": m["force_outer_n"],
                "jump_speeds_rpm": s["jump_speeds_rpm"],
                "whirl_ratios": s["whirl_ratios"],
                "ring_speed_ratio": s["ring_speed_ratio"],
            }
        )
    case = load_case("point_mass")
    ab = {"default": [], "0.03": []}
    peaks = {}
    for _ in range(1 if quick else 3):
        for label, tol in (("0.03", 0.03), ("default", None)):
            with tempfile.TemporaryDirectory() as d:
                t0 = time.perf_counter()
                r = ru.runup(case, t_end=t_end, out=os.path.join(d, "r"), progress=False, newton_tol=tol)
                _ = r.ring_speed_ratio
                ab[label].append(time.perf_counter() - t0)
                peaks[label] = {
                    "peak_pressure_inner_pa": float(r.film("inner", "peak_pressure_pa").max()),
                    "force_inner_n": float(r.film("inner", "force_n").max()),
                    "steps": r.stats["accepted"],
                    "jacobians": r.stats["jacobians"],
                    "newton_tol": r.meta["settings"]["newton_tol"],
                }
    newton_ab = {k: dict(_spread(v), **peaks[k]) for k, v in ab.items()}
    newton_ab["ratio_default_to_0.03"] = newton_ab["default"]["wall_median_s"] / newton_ab["0.03"]["wall_median_s"]
    return {"t_end_s": t_end or case.run.duration, "rows": rows, "newton_tol_ab": newton_ab}


# ------------------------------------------------------------------------------ five ways


def _window_case(rpm0, rpm1):
    t1 = (rpm1 - rpm0) / RATE_RPM_S
    return load_case("point_mass", {"speed_table": [[0.0, rpm0], [t1, rpm1]], "t_end": t1}), t1


def _start_state(rpm0, d):
    case = load_case("point_mass")
    r = ru.runup(case, t_end=rpm0 / RATE_RPM_S, dt=1e-3, out=os.path.join(d, f"start{rpm0:.0f}"), progress=False)
    return r.y[-1].copy()


def _frbfast(case, y0, T, rtol, atol, newton="auto"):
    """frbfast's integrator on a window, as runup() drives it (its Newton choice, the fused
    right-hand side and Jacobian), without the store."""
    _, newton, n_kin, use_jac, _, _ = ru.integrator_plan(
        registry.model_for(case), case.run.film, newton, case.options.literal_thesis_rule
    )
    p = point_mass.pack_params(case)
    tab = ru.load_table(case, case.run.film)
    work = np.empty(point_mass.N_WORK)
    y = y0.copy()
    st, stats = R.new_state(), R.new_stats()
    m = int(round(T / DT_OUT)) + 2
    oy, ot = np.empty((m, 9)), np.empty(m)
    flags, opts = R.settings(rtol, DT_OUT, use_jac=use_jac, newton=newton, n_kin=n_kin, n_margin=2)
    rhs, jac, _ = point_mass.compiled(contract.method_code(case))
    nw = R.radau_chunk(
        rhs,
        jac,
        point_mass.monitor_packed,
        flags,
        opts,
        st,
        y,
        T,
        p,
        tab,
        work,
        np.full(9, atol),
        0,
        oy,
        ot,
        *R.no_step_record(9),
        stats,
    )
    return ot[:nw].copy(), oy[:nw].copy(), {"steps": int(stats[1]), "rhs": int(stats[3]), "jacobians": int(stats[4])}


def _scipy(method, case, y0, T):
    p = point_mass.pack_params(case, "table")
    tab = ru.load_table(case, "table")
    work = np.empty(point_mass.N_WORK)
    rhs = point_mass.compiled(dispatch.METHOD_TABLE)[0]
    nfev = [0]

    def f(t, y):
        nfev[0] += 1
        d = np.empty(9)
        rhs(t, np.ascontiguousarray(y), p, tab, work, d)
        return d

    t_eval = np.arange(int(round(T / DT_OUT)) + 1) * DT_OUT
    t_eval = t_eval[t_eval <= T]
    sol = solve_ivp(f, (0.0, T), y0, method=method, rtol=case.run.rtol, atol=case.run.atol, t_eval=t_eval)
    # solve_ivp does not report its internal steps (sol.t holds the t_eval samples): RHS calls only
    return sol.t, sol.y.T.copy(), {"steps": None, "rhs": int(nfev[0]), "jacobians": int(sol.njev), "status": int(sol.status)}


def _analyse(case, t, y, film="table"):
    """Ring speed ratio curve, whirl ratios at 1 kHz and the jump speed of a window run."""
    p = point_mass.pack_params(case, film)
    res = ru.RunupResult(
        case=case,
        store="",
        t=t,
        y=y,
        meta={"settings": {"film": film}, "status": "complete", "stats": {k: 0 for k in ru.STAT_NAMES}},
        _p=p,
        _tab=ru.load_table(case, film),
    )
    out = {"rsr": res.ring_speed_ratio}
    try:
        s = summary.analyse(res, d_rpm=D_RPM).summary
        w = s["whirl_ratios"][0]
        out.update(wr1=w["ring_in_housing"], wr2=w["shaft_in_ring"], jump=primary_jump(s["jumps"]))
    except Exception as exc:  # noqa: BLE001 - a failed analysis is reported, not fatal
        out.update(wr1=None, wr2=None, jump=None, analysis_error=str(exc))
    return out


def _diff(a, b):
    if a is None or b is None or not np.isfinite(a) or not np.isfinite(b):
        return None
    return float(abs(a - b))


def _five_ways(quick):
    out = {}
    with tempfile.TemporaryDirectory() as d:
        for name, (rpm0, rpm1) in WINDOWS.items():
            if quick:  # 5 ms windows; reference with tables at rtol 1e-6
                rpm1 = rpm0 + QUICK_WINDOW_S * RATE_RPM_S
            y0 = _start_state(rpm0, d)
            case, T = _window_case(rpm0, rpm1)
            ref_case = case.with_options(film="exact")
            if quick:
                t_r, y_r, _ = _frbfast(case, y0, T, 1e-6, 1e-13)
                ref = _analyse(case, t_r, y_r, "table")
            else:
                t_r, y_r, _ = _frbfast(ref_case, y0, T, 1e-6, 1e-13)
                ref = _analyse(case, t_r, y_r, "exact")
            rows = []
            ways = [
                ("frbfast (tables)", lambda: _frbfast(case, y0, T, case.run.rtol, case.run.atol), 1 if quick else 3, "table"),
                (
                    "frbfast (tables, simplified Newton)",
                    lambda: _frbfast(case, y0, T, case.run.rtol, case.run.atol, "simplified"),
                    1 if quick else 3,
                    "table",
                ),
                ("frbfast (exact film)", lambda: _frbfast(ref_case, y0, T, case.run.rtol, case.run.atol), 1, "exact"),
                ("scipy LSODA", lambda: _scipy("LSODA", case, y0, T), 1 if quick else 3, "table"),
                ("scipy BDF", lambda: _scipy("BDF", case, y0, T), 1 if quick else 3, "table"),
                ("scipy Radau", lambda: _scipy("Radau", case, y0, T), 1, "table"),
            ]
            for label, fn, reps, film in ways:
                walls, (t, y, st) = _reps(fn, reps)
                a = _analyse(case, t, y, film)
                n = min(len(a["rsr"]), len(ref["rsr"]))
                dev = np.abs(a["rsr"][:n] - ref["rsr"][:n])
                rsr_err, rsr_med = float(np.nanmax(dev)), float(np.nanmedian(dev))
                rows.append(
                    dict(
                        method=label,
                        **_spread(walls),
                        **st,
                        rsr_err=rsr_err,
                        rsr_err_median=rsr_med,
                        wr1=a["wr1"],
                        wr2=a["wr2"],
                        jump_rpm=a["jump"],
                        wr1_err=_diff(a["wr1"], ref["wr1"]),
                        wr2_err=_diff(a["wr2"], ref["wr2"]),
                        jump_err_rpm=_diff(a["jump"], ref["jump"]),
                    )
                )
            base = rows[0]["wall_median_s"]
            for r in rows:
                r["ratio_to_frbfast_tables"] = r["wall_median_s"] / base
            out[name] = {
                "rpm": [rpm0, rpm1],
                "length_s": T,
                "rows": rows,
                "reference_method": "frbfast tables, rtol 1e-6" if quick else "frbfast exact films, rtol 1e-6",
                "reference": {"wr1": ref["wr1"], "wr2": ref["wr2"], "jump_rpm": ref["jump"]},
            }
    return out


# ------------------------------------------------------------------------------ scaling


def _scaling(quick):
    case = load_case("point_mass")
    lengths = (0.5 * QUICK_T_END_S, QUICK_T_END_S) if quick else (1.0, 3.0, 9.0)
    rows_t = []
    for T in lengths:
        with tempfile.TemporaryDirectory() as d:
            walls, _ = _reps(lambda: ru.runup(case, t_end=T, out=os.path.join(d, "r"), progress=False), 1)
        rows_t.append({"t_end_s": T, "rpm_end": RATE_RPM_S * T, "wall_s": walls[0], "wall_per_sim_s": walls[0] / T})
    # states: the same 0 -> 40,000 RPM run-up (1.6 s) for the point mass and the demonstrator
    T = QUICK_WINDOW_S if quick else 1.6
    spec = load_case("demonstrator")
    models = [
        ("point mass", case),
        ("demonstrator reduced (8 modes)", beam_case.from_spec(spec, n_modes=8)),
        ("demonstrator full", beam_case.from_spec(spec, n_modes=0)),
    ]
    rows_n = []
    for label, c in models:
        n_state = 9 if label == "point mass" else c.n_state
        stats = {}

        def one():
            with tempfile.TemporaryDirectory() as d:
                r = ru.runup(c, t_end=T, out=os.path.join(d, "r"), progress=False)
                stats.update(r.stats)

        walls, _ = _reps(one, 1 if quick else 3)
        rows_n.append(
            dict(model=label, n_state=n_state, t_end_s=T, **_spread(walls), steps=stats["accepted"], rhs=stats["rhs_evaluations"])
        )
    for r in rows_n:
        r["cost_ratio_to_point_mass"] = r["wall_median_s"] / rows_n[0]["wall_median_s"]
    return {"simulated_time": rows_t, "states": rows_n}


def run(quick=False):
    return {"full": _full(quick), "tolerance": _tolerance(quick), "five_ways": _five_ways(quick), "scaling": _scaling(quick)}


# ------------------------------------------------------------------------------ report


def _tolerance_markdown(tol):
    lines = [
        f"### Tolerance study: the default run-up ({tol['t_end_s']:g} s) at three tolerances",
        "",
        "What a user reads, as the tolerance tightens (film maxima over the integrator's accepted steps, "
        "with the speed where they occur; whirl ratios of ring in housing / shaft in ring):",
        "",
        "| rtol | wall (s) | steps | max peak pressure inner (MPa) | max pressure force inner (N) | "
        "max peak pressure outer (MPa) | max force outer (N) | jump speeds (RPM) | whirl ratios | "
        "ring speed ratio |",
        "|---:|---:|---:|---:|---:|---:|---:|---|---|---|",
    ]
    for r in tol["rows"]:
        m = lambda k, sc=1.0, f=".3f": f"{r[k]['value'] / sc:{f}} at {r[k]['rpm']:,.0f}" if r[k]["value"] is not None else "-"
        wr = "; ".join(
            f"{_f(w['ring_in_housing'], '.3f')} / {_f(w['shaft_in_ring'], '.3f')} at {w['shaft_hz']:g} Hz"
            for w in r["whirl_ratios"]
        )
        fr = r["ring_speed_ratio"]
        lines.append(
            f"| {r['rtol']:.0e} | {r['wall_s']:.2f} | {r['steps']:,} | {m('peak_pressure_inner_pa', 1e6)} | "
            f"{m('force_inner_n', 1.0, '.2f')} | {m('peak_pressure_outer_pa', 1e6)} | "
            f"{m('force_outer_n', 1.0, '.2f')} | {', '.join(f'{j:,.0f}' for j in r['jump_speeds_rpm']) or '-'} | "
            f"{wr} | {_f(fr['min'], '.4f')} .. {_f(fr['max'], '.4f')} |"
        )
    ab = tol["newton_tol_ab"]
    d, o = ab["default"], ab["0.03"]
    lines += [
        "",
        f"Newton tolerance of full Newton (A/B in one process, interleaved, {len(d['wall_s'])} rounds): "
        f"default {d['newton_tol']:g}: {d['wall_median_s']:.2f} s (median; {', '.join(f'{w:.2f}' for w in d['wall_s'])}), "
        f"{d['steps']:,} steps, {d['jacobians']:,} Jacobians, max inner peak pressure "
        f"{d['peak_pressure_inner_pa'] / 1e6:.3f} MPa, force {d['force_inner_n']:.2f} N; "
        f"0.03 (before): {o['wall_median_s']:.2f} s ({', '.join(f'{w:.2f}' for w in o['wall_s'])}), {o['steps']:,} steps, "
        f"{o['jacobians']:,} Jacobians, {o['peak_pressure_inner_pa'] / 1e6:.3f} MPa, {o['force_inner_n']:.2f} N. "
        f"Ratio of the medians default / 0.03: **{ab['ratio_default_to_0.03']:.2f}**.",
        "",
    ]
    return lines


def _f(v, fmt):
    return "-" if v is None else format(v, fmt)


def markdown(res):
    lines = ["## Run-up", ""]
    for label, f in res["full"].items():
        s = f["stats"]
        lines.append(
            f"Full `point_mass` run-up ({label}), tables, {f['t_end_s']:g} s simulated "
            f"(0 to {f['rpm_end']:,.0f} RPM), rtol 1e-3, atol 1e-10, output every 1e-5 s "
            f"({f['outputs']:,} samples), wall from the call to the ring speed ratio curve in memory "
            f"(store written): **{f['wall_median_s']:.2f} s** (median of "
            f"{len(f['wall_s'])}: {', '.join(f'{w:.2f}' for w in f['wall_s'])}); {s['accepted']:,} steps, "
            f"{s['newton_failures']:,} Newton failures, {s['rhs_evaluations']:,} RHS evaluations, "
            f"{s['jacobians']:,} Jacobians, {s['rhs_jumps']:,} shear jumps ({s.get('jump_steps', 0):,} "
            "stepped over)."
        )
        lines.append("")
    if "tolerance" in res:
        lines += _tolerance_markdown(res["tolerance"])
    for name, w in res["five_ways"].items():
        ref = w["reference"]
        lines += [
            f"### Five ways: {name} window, {w['rpm'][0]:,.0f} to {w['rpm'][1]:,.0f} RPM ({w['length_s']:g} s)",
            "",
            f"Same model and compiled RHS, thesis tolerances; errors against {w.get('reference_method', '')} "
            f"(reference whirl ratios at 1 kHz {_f(ref['wr1'], '.4f')} / {_f(ref['wr2'], '.4f')}, "
            f"jump {_f(ref['jump_rpm'], ',.0f')} RPM). Wall: median [min, max] of the repetitions.",
            "",
            "| method | wall (s) | [min, max] | ratio to frbfast tables | RHS calls | Jacobians | "
            "ring speed ratio err (max) | (median) | WR1 err | WR2 err | jump err (RPM) |",
            "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|",
        ]
        for r in w["rows"]:
            lines.append(
                f"| {r['method']} | {r['wall_median_s']:.3f} | [{r['wall_min_s']:.3f}, {r['wall_max_s']:.3f}] | "
                f"{r['ratio_to_frbfast_tables']:.2f} | {r['rhs']:,} | {r['jacobians']:,} | {r['rsr_err']:.1e} | "
                f"{r.get('rsr_err_median', float('nan')):.1e} | "
                f"{_f(r['wr1_err'], '.1e')} | {_f(r['wr2_err'], '.1e')} | {_f(r['jump_err_rpm'], ',.0f')} |"
            )
        lines.append("")
    sc = res["scaling"]
    lines += [
        "### Scaling",
        "",
        "Wall time against simulated time (point mass, tables; one run each; the cost per "
        "simulated second depends on the speed range, since the whirl frequencies rise with speed):",
        "",
        "| t_end (s) | to RPM | wall (s) | wall per simulated s |",
        "|---:|---:|---:|---:|",
    ]
    for r in sc["simulated_time"]:
        lines.append(f"| {r['t_end_s']:g} | {r['rpm_end']:,.0f} | {r['wall_s']:.2f} | {r['wall_per_sim_s']:.2f} |")
    lines += [
        "",
        "Against the number of states, the same run-up 0 to 40,000 RPM:",
        "",
        "| model | states | wall (s) | [min, max] | steps | RHS calls | cost ratio to point mass |",
        "|---|---:|---:|---|---:|---:|---:|",
    ]
    for r in sc["states"]:
        lines.append(
            f"| {r['model']} | {r['n_state']} | {r['wall_median_s']:.2f} | [{r['wall_min_s']:.2f}, "
            f"{r['wall_max_s']:.2f}] | {r['steps']:,} | {r['rhs']:,} | {r['cost_ratio_to_point_mass']:.2f} |"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    print(json.dumps(run(quick=True), indent=2, default=str))
