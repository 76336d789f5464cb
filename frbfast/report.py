"""Files for people: the summary and PNG figures of a run-up or of a measured signal, as
``frbfast runup`` and ``frbfast waterfall`` write them (the figures come from :mod:`frbfast.plots`,
the numbers from :mod:`frbfast.analysis`)."""

from __future__ import annotations

import contextlib
import gc
import json
from pathlib import Path

import numpy as np

from . import plots, plots_compare, plots_studies
from .analysis import measured, summary

DPI = 100


def save(fig, path):
    """Write a figure as PNG and free it (a figure is a web of reference cycles: collect it now,
    not at the next garbage-collection pass, so a long series of plots keeps a flat memory; inside
    :func:`figure_series` the collection looks only at what was made since the series began)."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    gc.collect()
    return str(path)


@contextlib.contextmanager
def figure_series():
    """A block that writes figures one after another: what was alive at its start (the run, its analysis,
    numba's and matplotlib's own objects) is moved out of the garbage collector's sight (``gc.freeze``), so
    that collecting each figure as it is freed traverses only the objects made since, not the whole heap
    (which took longer than drawing many a figure). Nested blocks freeze once; as a decorator
    (``@figure_series()``), the whole function is the block."""
    if gc.get_freeze_count():
        yield
        return
    gc.collect()
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()


def write_runup(result, analysis, out_dir, snapshot_rpm=None, figures=True, on_figure=None):
    """``summary.json`` and the standard figures of a run-up into ``out_dir``; the paths written
    (``on_figure(path)`` is called as each figure is written)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [str(summary.write_summary(analysis, out / "summary.json"))]
    if figures:
        paths += write_runup_figures(result, analysis, out, snapshot_rpm, on_figure)
    return paths


@figure_series()
def write_runup_figures(result, analysis, out_dir, snapshot_rpm=None, on_figure=None):
    """The standard PNG figures of a run-up (waterfall maps, 3-D waterfalls and order maps when
    the run has a waterfall; eccentricities, ring speed ratio, velocities, peak pressures, film
    forces, orbits and pressure profiles always, per FRB for a rotor on several, a locked ring's pin torque
    in place of its ring speed ratio; the temperatures and power losses of a thermal run)."""
    out = Path(out_dir)
    r = result
    paths = []

    def put(fig, path):
        written = save(fig, path)
        if on_figure is not None:
            on_figure(written)
        return written

    tracked = "probe" if "probe" in analysis.waterfalls else "shaft"  # the lines were tracked on it
    several = len(r.case.frbs) > 1
    for body, wf in analysis.waterfalls.items():  # none where the run is too short (summary's not_analysed)
        # one naming scheme for a rotor on several FRBs: every FRB's signals end in _frbK, the first's too
        name = f"{body}_frb{r.bearing + 1}" if several and body in ("shaft", "ring", "relative") else body
        paths.append(put(plots.waterfall_map(wf, analysis.lines if body == tracked else None), out / f"waterfall_{name}.png"))
        paths.append(put(plots.waterfall_3d(wf), out / f"waterfall3d_{name}.png"))
    if analysis.waterfalls:
        wf = analysis.waterfalls["shaft"]
        ring_hz = np.interp(wf.t_centre, r.t, r.ring_speed) / (2 * np.pi)
        paths.append(put(plots.order_map(wf), out / "orders_shaft.png"))
        if not r.ring_locked:  # a locked ring has no speed to take orders of
            paths.append(put(plots.order_map(wf, reference_hz=ring_hz, reference="ring", max_order=4.0), out / "orders_ring.png"))
    snaps = snapshot_rpm or plots.default_snapshots(analysis)
    n = len(r.case.frbs)
    for k in range(n):  # a rotor on several FRBs: each FRB's figures, suffixed _frb1, _frb2, ...
        rk = r.at_bearing(k) if n > 1 else r
        tag = f"_frb{k + 1}" if n > 1 else ""
        spin = "pin_torque" if rk.ring_locked else "ring_speed_ratio"  # a locked ring: what holds it
        for name in ("eccentricity", spin, "velocities", "peak_pressure", "film_force"):
            paths.append(put(getattr(plots, name)(rk), out / f"{name}{tag}.png"))
        paths.append(put(plots.orbits(rk, snaps), out / f"orbits{tag}.png"))
        paths.append(put(plots.pressure_profiles(rk, snaps), out / f"pressure_profiles{tag}.png"))
        if getattr(rk, "is_thermal", False):
            paths.append(put(plots.thermal_runup(rk), out / f"thermal{tag}.png"))
    return paths


def write_measured(res, out_dir, figures=True):
    """``waterfall_summary.json`` and the figures of a measured signal's analysis."""
    out = Path(out_dir)
    paths = [str(measured.write(res, out))]
    if figures:
        wf = res["waterfall"]
        with figure_series():
            paths.append(save(plots.waterfall_map(wf, res["lines"]), out / "waterfall.png"))
            paths.append(save(plots.waterfall_3d(wf), out / "waterfall3d.png"))
            paths.append(save(plots.order_map(wf), out / "orders_shaft.png"))
    return paths


def write_campbell(cb, dof, z, freq, dirs, vec, out_dir):
    """``campbell.png`` and ``mode_shapes.png`` of a Campbell analysis (shapes over the physical
    DOF ``dof`` at node positions ``z``, m)."""
    out = Path(out_dir)
    return [
        save(plots_studies.campbell(cb), out / "campbell.png"),
        save(plots_studies.mode_shapes(dof, z, freq, dirs, vec), out / "mode_shapes.png"),
    ]


def write_tornado(sweep_result, path, outputs=None):
    """The tornado plot of a one-at-a-time sweep as PNG."""
    from .sweep import tornado_panels

    return save(plots_studies.tornado(tornado_panels(sweep_result, outputs)), path)


def write_comparison(runs, out_dir, figures=True):
    """``compare.json`` (each run's headline numbers, :func:`frbfast.analysis.summary.headline`, and its
    whole summary) and ``compare.png`` (:func:`frbfast.plots.comparison`) of two run-ups, ``runs`` =
    [(label, result, analysis), ...], into ``out_dir``; the paths written."""
    out = Path(out_dir)
    doc = {
        "runs": [
            {"label": label, "case": r.case.name, "store": r.store, "headline": summary.headline(a.summary), "summary": a.summary}
            for label, r, a in runs
        ]
    }
    (out / "compare.json").write_text(json.dumps(doc, indent=2, default=float))
    paths = [str(out / "compare.json")]
    if figures:
        paths.append(save(plots_compare.comparison(runs), out / "compare.png"))
    return paths
