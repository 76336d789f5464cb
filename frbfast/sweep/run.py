"""One run of a sweep: the run-up, its analysis and its row of outputs (what a Dask task does)."""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

from .spec import OUTPUTS


def run_one(run, out_dir, whirl_hz=(1000.0,), parameters=(), base_values=None):
    """Run and analyse one run; never raises: a failure is a row with status "failed"."""
    from .. import runup as ru

    d = Path(out_dir) / "runs" / run.run_id
    d.mkdir(parents=True, exist_ok=True)
    ov = dict(run.overrides)
    row = {"index": run.index, "name": run.name, "run_id": run.run_id}
    for k in parameters:
        row[k] = ov.get(k, (base_values or {}).get(k))
    row.update(status="failed", error="", analysis_error="")
    t0 = time.perf_counter()
    result = None
    try:
        case = run.case()
        result = ru.runup(
            case,
            film=run.film,
            out=d / "run.zarr",
            dt=run.dt,
            t_end=run.t_end,
            progress=False,
            **({"h_min": run.h_min} if run.h_min is not None else {}),
        )
        row["status"] = "complete"
    except ru.RunupError as exc:
        row["error"] = str(exc)
        try:
            result = ru.load(exc.store, case)
        except Exception:  # noqa: BLE001 - the partial store is optional here
            result = None
    except Exception as exc:  # noqa: BLE001 - a run's failure is a row, not the sweep's end
        row["error"] = f"{type(exc).__name__}: {exc}"
    row["wall_time_s"] = time.perf_counter() - t0
    row["t_reached_s"] = float(result.t[-1]) if result is not None and len(result.t) else 0.0
    row.update(_outputs(result, whirl_hz, row))
    with open(d / "row.json", "w") as f:
        json.dump(row, f, indent=2)
    return row


def _nan_outputs(whirl_hz):
    out = {k: math.nan for k in OUTPUTS}
    out["jump_speeds_rpm"] = ""
    for hz in whirl_hz:
        out[f"wr1_at_{hz:g}hz"] = math.nan
        out[f"wr2_at_{hz:g}hz"] = math.nan
    return out


def _outputs(result, whirl_hz, row):
    out = _nan_outputs(whirl_hz)
    if result is None or len(result.t) < 3:
        return out
    from ..analysis import summary as analysis_summary

    try:
        s = analysis_summary.analyse(result, whirl_hz=whirl_hz).summary
    except Exception as exc:  # noqa: BLE001 - e.g. a run too short for one FFT block
        row["analysis_error"] = f"{type(exc).__name__}: {exc}"
        return out
    out["jump_speed_rpm"] = primary_jump(s["jumps"])
    out["jump_speeds_rpm"] = ";".join(f"{j['rpm']:.0f}" for j in s["jumps"])
    for w in s["whirl_ratios"]:
        hz = w["shaft_hz"]
        out[f"wr1_at_{hz:g}hz"] = math.nan if w["ring_in_housing"] is None else w["ring_in_housing"]
        out[f"wr2_at_{hz:g}hz"] = math.nan if w["shaft_in_ring"] is None else w["shaft_in_ring"]
    out["frsr_min"] = s["ring_speed_ratio"]["min"]
    out["frsr_max"] = s["ring_speed_ratio"]["max"]
    m = s["maxima"]
    out["eps_s_max"] = m["eps_s"]["value"]
    out["eps_r_max"] = m["eps_r"]["value"]
    out["eps_s_star_max"] = m["eps_s_star"]["value"]
    out["peak_pressure_inner_pa"] = m["peak_pressure_inner_pa"]["value"]
    out["peak_pressure_outer_pa"] = m["peak_pressure_outer_pa"]["value"]
    return out


def primary_jump(jumps):
    """The jump speed of a run (RPM): where the ring-in-housing whirl (whirl 1) vanishes; else
    the last change of the dominant whirl's body; NaN if neither happens in the run (the onset
    of a whirl at low speed is a jump event in the summary, but not the run's jump)."""
    for j in reversed(jumps):
        if any("ring in housing whirl vanishes" in e for e in j["events"]):
            return j["rpm"]
    for j in reversed(jumps):
        if any("dominant whirl changes" in e for e in j["events"]):
            return j["rpm"]
    return math.nan
