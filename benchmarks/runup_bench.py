"""Run-up cost: the full point-mass run-up, a segment against scipy's solve_ivp, cold start, memory.

The scipy runs drive the same compiled right-hand side (frbfast.models.point_mass.rhs_packed,
with the tables) through solve_ivp: what a careful Python user would write today. Accuracy of
each run is measured against a tight-tolerance reference of the same segment (frbfast, exact
films, rtol 1e-8): the ring speed ratio at the segment's end and the largest position error.
"""

import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

import frbfast.runup as ru
from frbfast.cases import load_case
from frbfast.models import point_mass as pm

SEGMENT_START_S = 2.28          # ~57,000 RPM, where the scipy step counts were measured
SEGMENT_LENGTH_S = 0.02
USE_JAC = 1


def _full(quick):
    case = load_case("point_mass")
    t_end = 1.0 if quick else case.duration
    reps = 1 if quick else 2
    walls, res = [], None
    for _ in range(reps):
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            res = ru.runup(case, t_end=t_end, out=os.path.join(d, "r"), progress=False)
            walls.append(time.perf_counter() - t0)
            stats = res.stats
    return {"t_end_s": t_end, "rpm_end": float(res.shaft_speed_rpm[-1]), "wall_s": walls,
            "wall_median_s": float(np.median(walls)), "stats": stats, "outputs": int(len(res.t))}


def _segment_start(d):
    case = load_case("point_mass")
    r = ru.runup(case, t_end=SEGMENT_START_S, dt=1e-3, out=os.path.join(d, "start"), progress=False)
    return r.y[-1].copy()


def _segment_case(y0):
    """The point-mass case from SEGMENT_START_S on, as a shifted speed profile."""
    case = load_case("point_mass")
    rpm0 = 25000.0 * SEGMENT_START_S
    return load_case("point_mass", {"speed_table": [[0.0, rpm0], [1.0, rpm0 + 25000.0]]}), y0


def _segment(quick):
    with tempfile.TemporaryDirectory() as d:
        y0 = _segment_start(d)
        case, y0 = _segment_case(y0)
        T = SEGMENT_LENGTH_S / (4 if quick else 1)
        p = pm.pack_params(case, "table")
        tab = ru._load_table("table")
        work = np.empty(pm.N_WORK)
        nfev = [0]

        def f(t, y):
            nfev[0] += 1
            d_ = np.empty(9)
            pm.rhs_packed(t, np.ascontiguousarray(y), p, tab, work, d_)
            return d_

        ref = _frbfast_segment(case.with_options(rtol=1e-8, film_method="exact"), y0, T, d, "ref")
        rows = []
        fr = _frbfast_segment(case, y0, T, d, "fast")
        rows.append(dict(method="frbfast (tables)", **fr["row"], **_acc(fr["y_end"], ref["y_end"], T)))
        fe = _frbfast_segment(case.with_options(film_method="exact"), y0, T, d, "exact")
        rows.append(dict(method="frbfast (exact film)", **fe["row"], **_acc(fe["y_end"], ref["y_end"], T)))
        for m in ("LSODA", "BDF", "Radau"):
            nfev[0] = 0
            t0 = time.perf_counter()
            sol = solve_ivp(f, (0.0, T), y0, method=m, rtol=case.rtol, atol=case.atol)
            wall = time.perf_counter() - t0
            rows.append(dict(method=f"scipy {m}", wall_s=wall, steps=int(sol.t.size - 1), rhs=int(nfev[0]),
                             status=int(sol.status), **_acc(sol.y[:, -1], ref["y_end"], T)))
        base = rows[0]["wall_s"]
        for r in rows:
            r["ratio_to_frbfast_tables"] = r["wall_s"] / base
        return {"start_s": SEGMENT_START_S, "length_s": T, "rpm_start": 25000.0 * SEGMENT_START_S, "rows": rows}


def _frbfast_segment(case, y0, T, d, tag):
    from frbfast.integrate import radau as R
    p = pm.pack_params(case)
    tab = ru._load_table(case.film_method)
    work = np.empty(pm.N_WORK)
    y = y0.copy()
    st, stats = R.new_state(), R.new_stats()
    oy, ot = np.empty((1, 9)), np.empty(1)
    t0 = time.perf_counter()
    R.radau_chunk(pm.rhs_packed, pm.jac_packed, USE_JAC, pm.monitor_packed, 2, 0, st, y, T, p, tab, work, case.rtol,
                  np.full(9, case.atol), 0.0, 0, oy, ot, stats, 1e-14, 1e9, 0.0, 10 ** 8)
    wall = time.perf_counter() - t0
    return {"y_end": y, "row": dict(wall_s=wall, steps=int(stats[1]), rhs=int(stats[3]), status=int(stats[8]))}


def _acc(y, yref, T):
    ws = (25000.0 * (SEGMENT_START_S + 0)) * 2 * np.pi / 60 + 2618.0 * T
    return {"ring_speed_ratio_err": float(abs(y[8] - yref[8]) / ws),
            "position_err_m": float(np.max(np.abs(y[:4] - yref[:4])))}


def _cold_start():
    code = ("import time; t0 = time.perf_counter(); import frbfast.runup as ru; from frbfast.cases import load_case; "
            "import tempfile, os; d = tempfile.mkdtemp(); "
            "ru.runup(load_case('point_mass'), t_end=0.01, out=os.path.join(d, 'r'), progress=False); "
            "print(time.perf_counter() - t0)")
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label in ("no cache (compiles)", "cache warm"):
            t0 = time.perf_counter()
            r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
            out[label] = {"in_process_s": float(r.stdout.strip().splitlines()[-1]), "process_s": time.perf_counter() - t0}
    return out


def _memory(quick):
    t_end = 0.5 if quick else 9.0
    code = ("import resource, tempfile, os, frbfast.runup as ru; from frbfast.cases import load_case; "
            f"d = tempfile.mkdtemp(); ru.runup(load_case('point_mass'), t_end={t_end}, dt=1e-5, "
            "out=os.path.join(d, 'r'), progress=False); "
            "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return {"t_end_s": t_end, "dt_s": 1e-5, "peak_rss_mb": int(r.stdout.strip().splitlines()[-1]) / 1024}


def run(quick=False):
    return {"full": _full(quick), "segment": _segment(quick), "cold_start": _cold_start(), "memory": _memory(quick)}


def markdown(res):
    f = res["full"]
    s = f["stats"]
    lines = ["## Run-up", "",
             f"Full `point_mass` run-up with tables, {f['t_end_s']:g} s simulated (0 to {f['rpm_end']:,.0f} RPM), "
             f"rtol 1e-3, atol 1e-10, output every 1e-5 s ({f['outputs']:,} samples): wall "
             f"{f['wall_median_s']:.2f} s (runs: {', '.join(f'{w:.2f}' for w in f['wall_s'])}); "
             f"{s['accepted']:,} accepted steps, {s['rejected']:,} rejected, {s['newton_failures']:,} Newton failures, "
             f"{s['rhs_evaluations']:,} RHS evaluations, {s['jacobians']:,} Jacobians.", ""]
    g = res["segment"]
    lines += [f"Segment of {g['length_s']:g} s from {g['rpm_start']:,.0f} RPM, same model and tables, thesis tolerances; "
              "errors against frbfast with exact films at rtol 1e-8:", "",
              "| method | wall (s) | ratio to frbfast tables | steps | RHS calls | ring speed ratio err | position err (m) |",
              "|---|---:|---:|---:|---:|---:|---:|"]
    for r in g["rows"]:
        lines.append(f"| {r['method']} | {r['wall_s']:.3f} | {r['ratio_to_frbfast_tables']:.1f} | {r['steps']:,} | "
                     f"{r['rhs']:,} | {r['ring_speed_ratio_err']:.1e} | {r['position_err_m']:.1e} |")
    c = res["cold_start"]
    lines += ["", "Cold start (fresh process: import, tables, a 0.01 s run-up): " +
              "; ".join(f"{k}: {v['in_process_s']:.1f} s in process, {v['process_s']:.1f} s with interpreter start"
                        for k, v in c.items()) + ".",
              "", f"Peak resident memory of a {res['memory']['t_end_s']:g} s run-up with output every 1e-5 s: "
              f"{res['memory']['peak_rss_mb']:.0f} MB."]
    return "\n".join(lines)
