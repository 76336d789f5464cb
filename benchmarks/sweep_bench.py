"""The thesis sensitivity study (nine point-mass run-ups) on a Dask LocalCluster, 1 and 2 workers.

Wall time end to end (cluster start, the nine runs, analysis, table), the speed-up from 1 to 2
workers, and the study's table (jump speed, whirl ratios at 1 kHz, ring speed ratio range).
--quick: a three-run sweep of 0.2 s run-ups instead.
"""

import tempfile
import time

from frbfast import sweep as sw

QUICK_SPEC = {
    "sweep": {"name": "quick", "base": "point_mass", "t_end": 0.2, "dt": 2e-5},
    "variants": [{"name": "larger L_inner", "L_inner": 5e-3}, {"name": "larger C_inner", "C_inner": 20e-6}],
}


def run(quick=False):
    spec = sw.build_spec(QUICK_SPEC) if quick else sw.load_spec("sensitivity")
    out = {"study": spec.name, "n_runs": len(spec.runs), "workers": {}}
    rows = None
    for n in (1, 2):
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            res = sw.sweep(spec, d, n_workers=n, progress=False)
            out["workers"][str(n)] = time.perf_counter() - t0
            rows = res.rows
    out["speedup_1_to_2"] = out["workers"]["1"] / out["workers"]["2"]
    keep = ("name", "status", "jump_speed_rpm", "wr1_at_1000hz", "wr2_at_1000hz", "frsr_min", "frsr_max", "wall_time_s", "error")
    out["rows"] = [{k: r.get(k) for k in keep} for r in rows]
    return out


def markdown(res):
    w = res["workers"]
    lines = [
        "## Sweep",
        "",
        f"`{res['study']}` ({res['n_runs']} run-ups) on a Dask LocalCluster, end to end: 1 worker "
        f"{w['1']:.1f} s, **2 workers {w['2']:.1f} s** (speed-up {res['speedup_1_to_2']:.2f}).",
        "",
        "| run | status | jump speed (RPM) | WR1 at 1 kHz | WR2 at 1 kHz | FRSR range | run wall (s) |",
        "|---|---|---:|---:|---:|---|---:|",
    ]
    fmt = lambda v, f: "-" if v is None or v != v else format(v, f)
    for r in res["rows"]:
        lines.append(
            f"| {r['name']} | {r['status']} | {fmt(r['jump_speed_rpm'], ',.0f')} | "
            f"{fmt(r['wr1_at_1000hz'], '.3f')} | {fmt(r['wr2_at_1000hz'], '.3f')} | "
            f"{fmt(r['frsr_min'], '.3f')} .. {fmt(r['frsr_max'], '.3f')} | {fmt(r['wall_time_s'], '.1f')} |"
        )
    return "\n".join(lines)
