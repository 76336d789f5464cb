"""A figure of two run-ups side by side (``frbfast compare``): their waterfalls, whirl lines, eccentricities
and ring speeds on shared axes (the figures of one run are :mod:`frbfast.plots`')."""

from __future__ import annotations

import numpy as np

from .analysis.modes import describe
from .plots import COLOURS, envelope, krpm, waterfall_map


def comparison(runs, axes=None):
    """Two run-ups side by side: ``runs`` is [(label, result, analysis), (label, result, analysis)]. Top
    row: each run's waterfall map (of the signal its lines were tracked on) with its lines; below, on
    shared axes, the subsynchronous whirl lines' frequencies and amplitudes, the largest shaft-in-ring
    eccentricity over each run's FRBs, and each FRB's ring speed ratio (a locked ring's is 0).
    ``axes``: six axes of your own (the two maps, then the four panels)."""
    if len(runs) != 2:
        raise ValueError(f"comparison: two runs, got {len(runs)}")
    if axes is None:
        import matplotlib.pyplot as plt

        fig, grid = plt.subplots(3, 2, figsize=(13.0, 13.0))
        axes = grid.ravel()
    axes = list(np.ravel(axes))
    fig, top, low = axes[0].figure, axes[:2], axes[2:6]
    styles = ("-o", "--s", ":^", "-.d")
    for k, (label, r, a) in enumerate(runs):
        body = "probe" if "probe" in a.waterfalls else "shaft"
        if body in a.waterfalls:
            waterfall_map(a.waterfalls[body], a.lines, ax=top[k], title=f"{label}: {a.waterfalls[body].label}")
        else:
            top[k].set_title(f"{label}: no waterfall (run too short)")
        for ln in a.lines:
            if ln.kind != "subsynchronous":
                continue
            name = describe(ln) if ln.mode else (ln.body or "whirl")
            colour = COLOURS.get(ln.body, "tab:red") if not ln.mode else None
            low[0].plot(krpm(ln.rpm), ln.freq_hz, styles[k % 4], ms=3, lw=1.0, color=colour, label=f"{label}: {name}")
            low[1].plot(krpm(ln.rpm), ln.amplitude, styles[k % 4], ms=3, lw=1.0, color=colour, label=f"{label}: {name}")
        n_frb = len(r.case.frbs)
        frbs = [r.at_bearing(b) if n_frb > 1 else r for b in range(n_frb)]
        eps = np.max([rb.eps_s_star for rb in frbs], axis=0)
        xe, ve = envelope(r.shaft_speed_rpm, eps)
        low[2].plot(krpm(xe), ve, lw=0.6, label=label)
        for b, rb in enumerate(frbs):
            tag = f" FRB {b + 1}" if n_frb > 1 else ""
            kind = " (ring locked)" if rb.ring_locked else ""
            xe, ve = envelope(r.shaft_speed_rpm, rb.ring_speed_ratio)
            low[3].plot(krpm(xe), ve, lw=0.8, ls=("-", "--")[k % 2], label=f"{label}{tag}{kind}")
    for ax, ylabel, title in (
        (low[0], "frequency (Hz)", "subsynchronous whirl lines"),
        (low[1], "amplitude (um)", "whirl line amplitudes"),
        (low[2], "eps_s* (-)", "largest shaft-in-ring eccentricity"),
        (low[3], "ring speed ratio w_r / w_s (-)", "ring speed ratio"),
    ):
        ax.set_xlabel("shaft speed (1000 RPM)")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    return fig
