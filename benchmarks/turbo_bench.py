"""The turbocharger case (finite-length films, its default): the full run-up's wall time against the point
mass's and against the same rotor on short films (interleaved, one process), its cost per simulated second,
and the reduced rotor against the full one on the same run-up (whirl ratios, jump speeds: what the reduction
costs in what a user reads)."""

import os
import tempfile
import time

import frbfast.runup as ru
from frbfast.analysis import summary
from frbfast.cases import load_case
from frbfast.models import rotor_case


def _one(case, t_end=None):
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        r = ru.runup(case, t_end=t_end, out=os.path.join(d, "r"), progress=False)
        wall = time.perf_counter() - t0
        a = summary.analyse(r)
    return wall, r.t[-1], r.stats, a.summary


def _read(s):
    lines = [
        {
            "body": ln["body"],
            "mode": ln.get("mode", ""),
            "rpm": [ln["rpm_start"], ln["rpm_end"]],
            "whirl_ratio_median": ln["whirl_ratio_median"],
        }
        for ln in s["lines"]
        if ln["kind"] == "subsynchronous"
    ]
    return {
        "jump_speeds_rpm": s["jump_speeds_rpm"],
        "jumps": s["jumps"],
        "lines": lines,
        "whirl_ratios": s["whirl_ratios"],
        "d_rpm": s["waterfall"]["d_rpm"] if s["waterfall"] else None,
    }


def _step(d_rpm):
    return "-: no waterfall in so short a run" if d_rpm is None else f"{d_rpm:g} RPM"


REPEATS = 3  # interleaved rounds of the three run-ups; each wall is the median
QUICK_T_END_S = 0.1  # --quick: the first 0.1 s of each run-up (the harness, not the figures)


def run(quick=False):
    t_end = QUICK_T_END_S if quick else None
    spec = load_case("turbocharger")
    pm = load_case("point_mass")
    reduced = rotor_case.build(spec)
    short = rotor_case.build(load_case("turbocharger", {"film_model": "short"}))
    rows = {"turbocharger reduced (8 modes)": [], "turbocharger reduced, short films": [], "point mass": []}
    out = {}
    for case in (reduced, short, pm):  # compiled (or loaded from numba's cache) before anything is timed
        ru.compile_for(case)
    for _ in range(1 if quick else REPEATS):  # interleaved: the three share the machine's noise
        for label, case in (
            ("turbocharger reduced (8 modes)", reduced),
            ("turbocharger reduced, short films", short),
            ("point mass", pm),
        ):
            wall, sim, stats, s = _one(case, t_end)
            rows[label].append(wall)
            out[label] = {
                "simulated_s": float(sim),
                "steps": stats["accepted"],
                "n_state": getattr(case, "n_state", 9),
                "read": _read(s),
                "rtol": case.run.rtol,
                "output_dt": case.run.output_dt,
            }
    for label, walls in rows.items():
        out[label]["wall_s"] = sorted(walls)[len(walls) // 2]
        out[label]["walls_s"] = walls
        out[label]["wall_per_simulated_s"] = out[label]["wall_s"] / out[label]["simulated_s"]
    for label, rtol in (("turbocharger full", 1e-3), ("turbocharger full, rtol 1e-4", 1e-4)):
        full = rotor_case.build(load_case("turbocharger", {"rtol": rtol}), n_modes=0)
        wall, sim, stats, s = _one(full, t_end)
        out[label] = {
            "simulated_s": float(sim),
            "steps": stats["accepted"],
            "n_state": full.n_state,
            "read": _read(s),
            "wall_s": wall,
            "wall_per_simulated_s": wall / sim,
            "rtol": rtol,
            "output_dt": full.run.output_dt,
        }
    out["cost_ratio_reduced_to_point_mass"] = (
        out["turbocharger reduced (8 modes)"]["wall_per_simulated_s"] / out["point mass"]["wall_per_simulated_s"]
    )
    out["cost_ratio_finite_to_short"] = (
        out["turbocharger reduced (8 modes)"]["wall_s"] / out["turbocharger reduced, short films"]["wall_s"]
    )
    return out


def _wr(r):
    w = r["read"]["whirl_ratios"][0]
    f = lambda v: "-" if v is None else f"{v:.4f}"
    return f"{f(w['ring_in_housing'])} / {f(w['shaft_in_ring'])}"


def markdown(res):
    red, pm = res["turbocharger reduced (8 modes)"], res["point mass"]
    runs = [
        ("turbocharger reduced (8 modes)", red),
        ("turbocharger full", res["turbocharger full"]),
        ("turbocharger full, rtol 1e-4", res["turbocharger full, rtol 1e-4"]),
        ("turbocharger reduced, short films", res["turbocharger reduced, short films"]),
        ("point mass", pm),
    ]
    lines = [
        "## The turbocharger run-up",
        "",
        "The bundled `turbocharger` case (two thesis FRBs under an assumed 67 g rotor; finite-length films by "
        "table, its default; thesis tolerances unless stated), 0 to 225,000 RPM at 25,000 RPM/s, against the "
        "same reduced rotor on short films and the full `point_mass` run-up (the three interleaved in one "
        "process, median of three after a compiling run of each) and against the full (unreduced) rotor (one run each):",
        "",
        "| model | states | rtol | output interval (s) | simulated (s) | wall (s) | wall per simulated s | steps |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for label, r in runs:
        lines.append(
            f"| {label} | {r['n_state']} | {r['rtol']:.0e} | {r.get('output_dt', 0):.0e} | "
            f"{r['simulated_s']:.3g} | {r['wall_s']:.2f} | {r['wall_per_simulated_s']:.3f} | {r['steps']:,} |"
        )
    lines += [
        "",
        f"Cost per simulated second, reduced turbocharger / point mass: "
        f"**{res['cost_ratio_reduced_to_point_mass']:.2f}x**; the finite films against short films on "
        f"the same rotor: **{res['cost_ratio_finite_to_short']:.2f}x**.",
        "",
        f"What a user reads (waterfall step {_step(red['read']['d_rpm'])}; whirl ratios at 1 kHz: ring in "
        "housing / shaft in ring):",
        "",
        "| model | jump speeds (RPM) | whirl ratios at 1 kHz | subsynchronous lines (mode, body, RPM range, "
        "median whirl ratio) |",
        "|---|---|---|---|",
    ]
    for label, r in runs[:4]:
        ls = "; ".join(
            f"{x['mode']} {x['body']} {x['rpm'][0]:,.0f}..{x['rpm'][1]:,.0f} WR {x['whirl_ratio_median']:.3f}"
            for x in r["read"]["lines"]
        )
        lines.append(f"| {label} | {', '.join(f'{j:,.0f}' for j in r['read']['jump_speeds_rpm']) or '-'} | {_wr(r)} | {ls} |")
    return "\n".join(lines)
