"""The run-up analysis on measured time signals (``frbfast waterfall FILE.csv``).

A CSV file with a header row; one column of times (s, uniform), one of the signal, and either a
column of the shaft speed or a speed range over which the speed rises linearly with time. The
same waterfall, order analysis and whirl tracking as for simulations; with one signal the
subsynchronous lines cannot be labelled by body, so whirl ratios are reported per line.

waterfall_summary.json keys: file, signal, rpm_range, waterfall (t_block_s, d_rpm,
resolution_hz, amplitude), lines (as in summary.json, body empty), jumps, jump_speeds_rpm,
whirl_ratios ([{shaft_hz, rpm, subsynchronous: [ratios of the lines present, strongest first]}]).
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import numpy as np

from ..params import ParameterError, read_text
from . import spectra, tracking

TO_RPM = {"rpm": 1.0, "hz": 60.0, "rad/s": 60.0 / (2.0 * np.pi)}


JITTER_FRACTION = 0.02  # a measured speed may dip below its running maximum by 2 % of the run-up's range


def read_columns(path, names):
    """The named columns of a CSV file as float arrays; ParameterError for a missing file or column."""
    p = Path(path)
    if not p.is_file():
        raise ParameterError(f"file {str(p)!r}: no such file")
    rows = list(csv.reader(io.StringIO(read_text(p, "file", "a CSV file"))))
    if len(rows) < 2:
        raise ParameterError(f"file {str(p)!r}: needs a header row and data rows")
    header = [h.strip() for h in rows[0]]
    for k, r in enumerate(rows[1:], start=2):
        if r and len(r) != len(header):
            raise ParameterError(f"file {str(p)!r}, line {k}: {len(r)} fields, the header has {len(header)}")
    out = {}
    for n in names:
        if n not in header:
            raise ParameterError(f"file {str(p)!r}: no column {n!r}; columns are {', '.join(header)}")
        j = header.index(n)
        try:
            out[n] = np.array([float(r[j]) for r in rows[1:] if r], float)
        except (ValueError, IndexError) as exc:
            raise ParameterError(f"file {str(p)!r}, column {n!r}: not a number ({exc})") from None
        if not np.all(np.isfinite(out[n])):
            raise ParameterError(f"file {str(p)!r}, column {n!r}: contains non-finite values")
    return out


def analyse_csv(
    path,
    signal,
    time_col="t",
    speed_col=None,
    rpm_range=None,
    t_block=spectra.DEFAULT_T_BLOCK_S,
    d_rpm=spectra.DEFAULT_D_RPM,
    whirl_hz=(1000.0,),
    speed_unit="rpm",
):
    """Waterfall, order spectra, lines, jumps and whirl ratios of one measured signal."""
    if (speed_col is None) == (rpm_range is None):
        raise ParameterError("give exactly one of --speed COLUMN and --rpm-range A B")
    if speed_unit not in TO_RPM:
        raise ParameterError(f"speed_unit = {speed_unit!r}: allowed {', '.join(TO_RPM)}")
    cols = read_columns(path, [time_col, signal] + ([speed_col] if speed_col else []))
    t = cols[time_col]
    dt = spectra.check_time_base(t, name=f"column {time_col!r}")
    if t.size * dt < t_block:
        raise ParameterError(f"signal too short: {t.size * dt:.4g} s of data, one block needs t_block = {t_block:g} s")
    if speed_col:
        rpm = cols[speed_col] * TO_RPM[speed_unit]
        if np.any(rpm < 0):
            k = int(np.argmin(rpm))
            raise ParameterError(
                f"column {speed_col!r}: shaft speed {cols[speed_col][k]:g} {speed_unit} at "
                f"t = {t[k]:g} s: allowed >= 0 (a run-up's speed, not signed)"
            )
    else:
        a, b = float(rpm_range[0]), float(rpm_range[1])
        if not (0 <= a < b):
            raise ParameterError(f"--rpm-range {a:g} {b:g}: need 0 <= A < B (a run-up)")
        rpm = a + (b - a) * (t - t[0]) / (t[-1] - t[0])
    if np.any(np.diff(rpm) < 0):
        # measured speeds jitter: the waterfall needs a monotone speed, keep the running maximum, unless
        # the speed falls by more than jitter (a run-down, or a run-up that stops and falls back)
        top = np.maximum.accumulate(rpm)
        k = int(np.argmax(top - rpm))
        span = float(top[-1] - rpm[0])
        if top[k] - rpm[k] > JITTER_FRACTION * max(span, 0.0) or span <= 0.0:
            raise ParameterError(
                f"column {speed_col!r}: the shaft speed falls from {top[k] / TO_RPM[speed_unit]:g} "
                f"to {rpm[k] / TO_RPM[speed_unit]:g} {speed_unit} (by t = {t[k]:g} s): the "
                "waterfall needs a run-up, a speed that rises; analyse a run-down with its rows "
                "in reverse order, or the rising part alone"
            )
        rpm = top
    wf = spectra.waterfall(
        t, cols[signal], rpm, t_block=t_block, d_rpm=d_rpm, label=signal, rpm_range=spectra.resolvable_range(rpm, t_block)
    )
    lines = tracking.track(wf)
    jl = tracking.jumps(lines, wf)
    ratios = []
    for hz in whirl_hz:
        r = 60.0 * hz
        present = sorted(
            (
                (float(np.interp(r, ln.rpm, ln.amplitude)), ln.ratio_at(r))
                for ln in lines
                if ln.kind == "subsynchronous" and ln.ratio_at(r) is not None
            ),
            reverse=True,
        )
        ratios.append({"shaft_hz": float(hz), "rpm": r, "subsynchronous": [q for _, q in present]})
    summary = {
        "file": str(path),
        "signal": signal,
        "rpm_range": [float(wf.rpm[0]), float(wf.rpm[-1])],
        "waterfall": {
            "t_block_s": wf.t_block,
            "d_rpm": d_rpm,
            "resolution_hz": wf.resolution_hz,
            "amplitude": "single-sided peak amplitude in the signal's unit, Hann window, mean removed",
        },
        "lines": [ln.as_dict() for ln in lines],
        "jumps": jl,
        "jump_speeds_rpm": [j["rpm"] for j in jl],
        "whirl_ratios": ratios,
    }
    return {"waterfall": wf, "lines": lines, "summary": summary}


def write(res, out):
    """``waterfall_summary.json`` of an analysis into the directory ``out`` (the plots:
    :func:`frbfast.report.write_measured`)."""
    out = Path(out)
    with open(out / "waterfall_summary.json", "w") as f:
        json.dump(res["summary"], f, indent=2)
    return out / "waterfall_summary.json"


def format_summary(s):
    out = [f"waterfall of {s['signal']!r} in {s['file']}, {s['rpm_range'][0]:,.0f} .. {s['rpm_range'][1]:,.0f} RPM"]
    out.append(f"  jump speeds (RPM)   {', '.join(f'{r:,.0f}' for r in s['jump_speeds_rpm']) or 'none'}")
    for w in s["whirl_ratios"]:
        out.append(f"  whirl ratios at {w['shaft_hz']:g} Hz   {', '.join(f'{q:.3f}' for q in w['subsynchronous']) or '-'}")
    for ln in s["lines"]:
        out.append(
            f"  {ln['kind']:<15s} {ln['rpm_start']:>9,.0f} .. {ln['rpm_end']:>9,.0f} RPM, "
            f"ratio {ln['whirl_ratio_median']:.3f}, max {ln['amplitude_max']:.3g}"
        )
    return "\n".join(out)
