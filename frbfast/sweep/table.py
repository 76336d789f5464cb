"""The sweep table (sweep.csv, sweep.zarr), its text form, and the one-at-a-time study's tornado
bars (the figure: :func:`frbfast.plots_studies.tornado`)."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from .. import params


def write_table(spec, rows, out):
    """The sweep table as ``sweep.csv`` and ``sweep.zarr`` (one array per column)."""
    import zarr

    out = Path(out)
    keys = list(rows[0]) if rows else []
    with open(out / "sweep.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow(r)
    g = zarr.open_group(str(out / "sweep.zarr"), mode="w", zarr_format=3)
    for k in keys:
        vals = [r.get(k) for r in rows]
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) or v is None for v in vals):
            g.create_array(k, data=np.array([math.nan if v is None else float(v) for v in vals]))
        else:
            a = g.create_array(k, shape=(len(vals),), dtype=str)
            a[:] = np.array(["" if v is None else str(v) for v in vals], dtype=object)
    g.attrs["frbfast_sweep"] = {
        "name": spec.name,
        "base": spec.base,
        "kind": spec.kind,
        "parameters": spec.parameters,
        "n_runs": len(spec.runs),
        "n_rows": len(rows),
    }


def read_table(out):
    """Rows of a sweep's table (from sweep.zarr) as a dict of column arrays."""
    import zarr

    g = zarr.open_group(str(Path(out) / "sweep.zarr"), mode="r")
    return {k: np.asarray(g[k][:]) for k in g.array_keys()}


def tornado_bars(result, output):
    """The bars of one tornado panel: [(variant name, change vs the reference in %, or None where
    the variant or the reference has no value)], largest change first, the ones without a value last."""
    rows = result.rows
    ref = next((r for r in rows if r["name"] == "reference"), None)
    if ref is None:
        raise params.ParameterError("tornado: the sweep has no reference run (one-at-a-time variants)")
    base = ref.get(output)
    bars = []
    for r in rows:
        if r is ref:
            continue
        v = r.get(output)
        ok = r.get("status") == "complete" and _finite(v) and _finite(base) and base != 0
        bars.append((r["name"], 100.0 * (float(v) - float(base)) / float(base) if ok else None))
    return sorted(bars, key=lambda b: (b[1] is None, -abs(b[1]) if b[1] is not None else 0.0))


def _finite(v):
    return v is not None and not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(v)


def tornado_panels(result, outputs=None):
    """The panels of a tornado plot: [(output, reference value or None, :func:`tornado_bars`)],
    by default for the jump speed, both whirl ratios and the ring speed ratio range."""
    hz = result.spec.whirl_hz[0]
    outputs = outputs or ["jump_speed_rpm", f"wr1_at_{hz:g}hz", f"wr2_at_{hz:g}hz", "frsr_min", "frsr_max"]
    ref = next((r for r in result.rows if r["name"] == "reference"), None)
    out = []
    for o in outputs:
        base = ref.get(o) if ref else None
        out.append((o, float(base) if _finite(base) else None, tornado_bars(result, o)))
    return out


def format_table(result):
    """The sweep's rows as a short text table."""
    hz = result.spec.whirl_hz[0]
    cols = [
        ("name", "{:<22s}"),
        ("status", "{:<9s}"),
        ("jump_speed_rpm", "{:>10,.0f}"),
        (f"wr1_at_{hz:g}hz", "{:>8.3f}"),
        (f"wr2_at_{hz:g}hz", "{:>8.3f}"),
        ("frsr_min", "{:>7.3f}"),
        ("frsr_max", "{:>7.3f}"),
        ("wall_time_s", "{:>7.1f}"),
    ]
    head = ["run", "status", "jump RPM", "WR1", "WR2", "FRSR lo", "FRSR hi", "wall s"]
    lines = ["  ".join(f"{h:>{len(f.format('x' * 0) if 's' in f else f.format(0.0))}}" for h, (_, f) in zip(head, cols))]
    for r in result.rows:
        cells = []
        for k, f in cols:
            v = r.get(k)
            width = len(f.format("") if "s" in f else f.format(0.0))
            if v is None or (isinstance(v, float) and math.isnan(v)):
                cells.append(f"{'-':>{width}}")  # no value (no jump, no whirl, a failed run)
                continue
            try:
                cells.append(f.format(v))
            except (ValueError, TypeError):
                cells.append(f"{v!s:>{width}}")
        lines.append("  ".join(cells))
        if r.get("error"):
            lines.append(f"      error: {r['error']}")
    return "\n".join(lines)
