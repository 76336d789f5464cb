"""Figures of a run-up and its analysis (matplotlib). Every function returns a
``matplotlib.figure.Figure`` and draws into ``ax`` (or ``axes``) when given one; none writes a
file or switches the backend (:mod:`frbfast.report` writes the PNG files of ``frbfast runup``).

    fig = frbfast.plots.waterfall(result)            # the shaft's waterfall map, analysed on the way
    fig = frbfast.plots.eccentricity(result, ax=ax)  # into an axes of your own

All axes carry units; speeds are shown in RPM (SI inside). Curves of full-length arrays are drawn
as their envelope (the smallest and largest value of each of ENVELOPE_BINS speed bins), so every
extreme stays visible. Film outputs are plotted at the integrator's accepted steps
(:mod:`frbfast.results`).
"""

from __future__ import annotations

import math

import numpy as np

from .analysis.modes import describe

FIGSIZE = (8.0, 5.0)
COLOURS = {"ring in housing": "tab:orange", "shaft in ring": "tab:blue", "synchronous": "k", "harmonic": "0.4"}
# tracked whirl lines on a waterfall map: one colour per mode and film, bright on the dark map
LINE_COLOURS = {
    "ring in housing": "#00e5ff",
    "shaft in ring": "#ff3df5",
    "conical inner-film": "#ff3df5",
    "cylindrical inner-film": "#ffd400",
    "mixed inner-film": "#ff8c00",
    "conical outer-film": "#00e5ff",
    "cylindrical outer-film": "#7cff00",
    "mixed outer-film": "#ffffff",
}
SPARE_COLOURS = ("#ff4d4d", "#b388ff", "#00ffa2", "#ffe082")


def new_axes(ax=None, figsize=FIGSIZE, **kw):
    """(figure, axes): a new figure (pyplot's, whatever its backend) or the given axes' own."""
    if ax is not None:
        return ax.figure, ax
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=figsize)
    return fig, fig.add_subplot(**kw)


def axes_row(axes, n, figsize):
    """(figure, list of n axes) for a row of panels, new or given."""
    if axes is not None:
        axes = list(np.ravel(axes))
        return axes[0].figure, axes
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, n, figsize=figsize, squeeze=False)
    return fig, list(ax[0])


def krpm(rpm):
    """Shaft speeds (RPM) in the axes' unit, 1000 RPM."""
    return np.asarray(rpm) / 1000.0


def _map(ax, x, y, c, vmin, vmax):
    """Colour map of c (len(y), len(x)) on uniform axes x, y, each cell centred on its node (an
    image: a mesh of this size would cost tens of MB of vertices); a non-uniform axis is drawn as
    a mesh."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    uniform = all(v.size > 1 and np.allclose(np.diff(v), (v[-1] - v[0]) / (v.size - 1), rtol=1e-6, atol=0) for v in (x, y))
    if not uniform:
        return ax.pcolormesh(x, y, c, shading="nearest", cmap="viridis", vmin=vmin, vmax=vmax)
    dx, dy = (x[-1] - x[0]) / (x.size - 1), (y[-1] - y[0]) / (y.size - 1)
    return ax.imshow(
        c,
        origin="lower",
        aspect="auto",
        interpolation="nearest",
        cmap="viridis",
        vmin=vmin,
        vmax=vmax,
        extent=(x[0] - dx / 2, x[-1] + dx / 2, y[0] - dy / 2, y[-1] + dy / 2),
    )


def waterfall_map(wf, lines=None, ax=None, f_max_orders=1.25, title=None):
    """2-D colour map of a :class:`frbfast.analysis.spectra.Waterfall` (speed x frequency, dB re
    1 um) with the 0.5x and 1x order lines and the tracked subsynchronous ``lines``."""
    fig, ax = new_axes(ax)
    fmax = f_max_orders * wf.shaft_hz.max()
    k = wf.freq_hz <= fmax
    amp = 20 * np.log10(np.maximum(wf.amplitude[:, k], 1e-6))
    m = _map(ax, krpm(wf.rpm), wf.freq_hz[k], amp.T, vmin=amp.max() - 60, vmax=amp.max())
    fig.colorbar(m, ax=ax, label=f"amplitude (dB re 1 {wf.unit})")
    for order, ls in ((0.5, "--"), (1.0, "-")):
        ax.plot(krpm(wf.rpm), order * wf.shaft_hz, "w", ls=ls, lw=0.8, label=f"{order:g}x")
    spare = iter(SPARE_COLOURS * 4)
    colours = dict(LINE_COLOURS)
    for ln in lines or []:
        if ln.kind == "subsynchronous":
            name = describe(ln) if ln.mode else (ln.body or "whirl")  # a rotor's lines: mode and film
            if name not in colours:
                colours[name] = next(spare, "#ff4d4d")
            ax.plot(krpm(ln.rpm), ln.freq_hz, "-o", lw=1.6, ms=3.5, mec="k", mew=0.4, color=colours[name], label=f"{name} whirl")
    h, lab = ax.get_legend_handles_labels()
    uniq = dict(zip(lab, h))
    ax.legend(uniq.values(), uniq.keys(), loc="upper left", fontsize=8)
    ax.set_xlabel("shaft speed (1000 RPM)")
    ax.set_ylabel("frequency (Hz)")
    ax.set_ylim(0, fmax)
    ax.set_title(title or f"waterfall: {wf.label}")
    return fig


def waterfall(result, body="shaft", analysis=None, ax=None):
    """The waterfall map of one body's x motion ("shaft", "ring" or "relative") of a run-up, with
    its tracked lines; ``analysis`` (frbfast.analysis.summary.analyse) is made if not given."""
    from .analysis import summary
    from .params import check_choice

    check_choice("body", body, tuple(summary.BODIES))
    a = analysis if analysis is not None else summary.analyse(result)
    if body not in a.waterfalls:
        raise ValueError(f"no waterfall: {a.summary['not_analysed'][0]['why']}")
    return waterfall_map(a.waterfalls[body], a.lines if body == "shaft" else None, ax=ax)


def waterfall_3d(wf, ax=None, f_max_orders=1.25, every=None, title=None):
    """3-D waterfall like the thesis's: one spectrum line per speed, amplitude up (``ax`` a 3-D axes)."""
    fig, ax = new_axes(ax, projection="3d")
    fmax = f_max_orders * wf.shaft_hz.max()
    k = wf.freq_hz <= fmax
    step = every or max(1, len(wf.rpm) // 60)
    for i in range(0, len(wf.rpm), step):
        ax.plot(wf.freq_hz[k], np.full(k.sum(), wf.rpm[i] / 1000.0), wf.amplitude[i, k], lw=0.6, color="tab:blue")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("shaft speed (1000 RPM)")
    ax.set_zlabel(f"amplitude ({wf.unit})")
    ax.view_init(elev=35, azim=-60)
    ax.set_title(title or f"waterfall: {wf.label}")
    return fig


def order_map(wf, reference_hz=None, reference="shaft", max_order=1.25, ax=None):
    """The waterfall against orders of the shaft speed (or of ``reference_hz`` per block: the ring's)."""
    from .analysis.spectra import order_spectra

    orders, amp = order_spectra(wf, reference_hz, max_order=max_order)
    fig, ax = new_axes(ax)
    a = 20 * np.log10(np.maximum(amp, 1e-6))
    m = _map(ax, krpm(wf.rpm), orders, a.T, vmin=a.max() - 60, vmax=a.max())
    fig.colorbar(m, ax=ax, label=f"amplitude (dB re 1 {wf.unit})")
    ax.set_xlabel("shaft speed (1000 RPM)")
    ax.set_ylabel(f"order of the {reference} speed (-)")
    ax.set_title(f"order analysis ({reference} speed): {wf.label}")
    return fig


ENVELOPE_BINS = 2000  # a curve is drawn as the min and max of each of these speed bins


def envelope(x, v, n_bins=ENVELOPE_BINS):
    """(x, v) reduced to the smallest and largest v of each of ``n_bins`` consecutive index
    ranges, in order: what a plot of a few thousand pixels can show, every extreme kept.

    In each range the first smallest and the first largest value that is not NaN (as numpy's
    ``nanargmin`` and ``nanargmax`` pick them), the earlier of the two first; a range of NaN only
    gives its first point twice."""
    x, v = np.asarray(x, float), np.asarray(v, float)
    if x.size <= 2 * n_bins:
        return x, v
    starts = np.linspace(0, x.size, n_bins + 1).astype(int)[:-1]
    first_min = _first_extreme(v, starts, np.minimum, np.inf)
    first_max = _first_extreme(v, starts, np.maximum, -np.inf)
    idx = np.empty(2 * n_bins, dtype=np.int64)
    idx[0::2], idx[1::2] = np.minimum(first_min, first_max), np.maximum(first_min, first_max)
    return x[idx], v[idx]


def _first_extreme(v, starts, reduce, fill):
    """Index into ``v`` of the first extreme (``reduce`` np.minimum or np.maximum, NaN skipped) of each
    range ``starts[k] .. starts[k + 1]`` (the last to the end); a range of NaN only: its start."""
    valid = ~np.isnan(v)
    filled = np.where(valid, v, fill)
    extreme = reduce.reduceat(filled, starts)
    range_of = np.repeat(np.arange(starts.size), np.diff(np.append(starts, v.size)))
    hits = np.flatnonzero(valid & (filled == extreme[range_of]))
    found, first = np.unique(range_of[hits], return_index=True)
    out = starts.copy()
    out[found] = hits[first]
    return out


def curves(rpm, series, ylabel, title, ax=None):
    """Curves against shaft speed (RPM); each series is (label, values) or (label, a function
    giving them): a function is called only when its curve is drawn, so one full-length array
    lives at a time. Each curve is drawn as its :func:`envelope`."""
    fig, ax = new_axes(ax)
    for label, v in series:
        xe, ve = envelope(rpm, v() if callable(v) else v)
        ax.plot(krpm(xe), ve, lw=0.6, label=label)
    ax.set_xlabel("shaft speed (1000 RPM)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    if len(series) > 1:
        ax.legend(fontsize=8)
    return fig


def eccentricity(r, ax=None):
    """eps_s, eps_r and eps_s* [4.3]-[4.5] against speed."""
    return curves(
        r.shaft_speed_rpm,
        [
            ("eps_s (shaft in housing)", lambda: r.eps_s),
            ("eps_r (ring in housing)", lambda: r.eps_r),
            ("eps_s* (shaft in ring)", lambda: r.eps_s_star),
        ],
        "eccentricity ratio (-)",
        "eccentricities",
        ax,
    )


def ring_speed_ratio(r, ax=None):
    """The floating ring speed ratio w_r / w_s [4.6] against speed."""
    return curves(
        r.shaft_speed_rpm,
        [("FRSR", lambda: r.ring_speed_ratio)],
        "ring speed ratio w_r / w_s (-)",
        "floating ring speed ratio",
        ax,
    )


def pin_torque(r, ax=None):
    """A locked ring's pin torque (N m, :attr:`frbfast.results.RunupResult.pin_torque_nm`) against speed, at the
    integrator's steps."""
    return curves(
        r.step_shaft_speed_rpm,
        [("pin torque", lambda: r.pin_torque_nm)],
        "pin torque on the ring (N m)",
        "anti-rotation pin torque (semi-floating ring)",
        ax,
    )


def velocities(r, ax=None):
    """Radial and tangential velocities of shaft and ring about the housing centre (m/s)."""
    return curves(
        r.shaft_speed_rpm,
        [
            (f"{body} {comp}", lambda body=body, comp=comp: r.velocity(body, comp))
            for body in ("shaft", "ring")
            for comp in ("radial", "tangential")
        ],
        "velocity (m/s)",
        "radial and tangential velocities about the housing centre",
        ax,
    )


def peak_pressure(r, ax=None):
    """Peak pressures of both films (MPa abs) at the integrator's accepted steps."""
    return curves(
        r.step_shaft_speed_rpm,
        [("inner film", r.film("inner", "peak_pressure_pa") / 1e6), ("outer film", r.film("outer", "peak_pressure_pa") / 1e6)],
        "peak pressure (MPa abs)",
        "peak film pressures (at the integrator's steps)",
        ax,
    )


def film_force(r, ax=None):
    """Pressure force magnitudes of both films (N) at the integrator's accepted steps."""
    return curves(
        r.step_shaft_speed_rpm,
        [("inner film", r.film("inner", "force_n")), ("outer film", r.film("outer", "force_n"))],
        "pressure force magnitude (N)",
        "film pressure forces (at the integrator's steps)",
        ax,
    )


def default_snapshots(analysis):
    """The speeds of the reported whirl ratios (1 kHz by default) and 90 % of the top speed."""
    lo, hi = analysis.summary["rpm_range"]
    pts = [w["rpm"] for w in analysis.summary["whirl_ratios"] if lo <= w["rpm"] <= hi]
    pts.append(0.9 * hi)
    return [float(round(p, -3)) for p in pts]


def _window(r, rpm, revs=10):
    """Indices of ~revs shaft revolutions around the time ``rpm`` is reached."""
    w = r.shaft_speed_rpm
    i = int(np.searchsorted(w, rpm))
    i = min(max(i, 1), len(w) - 1)
    dt = r.t[1] - r.t[0]
    n = int(revs * 60.0 / max(w[i], 1.0) / dt)
    return slice(max(0, i - n), i), i


def orbits(r, rpms, axes=None):
    """Orbits of the shaft and ring centres (um) over ~10 revolutions before each speed (RPM),
    with the clearance circles and the unbalance direction at the last instant."""
    fig, axes = axes_row(axes, len(rpms), (4.2 * len(rpms), 4.4))
    g = r.geometry
    for ax, rpm in zip(axes, rpms):
        sl, i = _window(r, rpm)
        ax.plot(r.state("y_s")[sl] * 1e6, r.state("x_s")[sl] * 1e6, lw=0.6, label="shaft")
        ax.plot(r.state("y_r")[sl] * 1e6, r.state("x_r")[sl] * 1e6, lw=0.6, label="ring")
        th = np.linspace(0, 2 * np.pi, 200)
        for c, ls in ((g.C_outer, "--"), (g.C_inner + g.C_outer, ":")):
            ax.plot(c * 1e6 * np.sin(th), c * 1e6 * np.cos(th), "k", ls=ls, lw=0.5)
        beta = r.unbalance_angle(r.t[i])
        R0 = 0.8 * (g.C_inner + g.C_outer) * 1e6
        ax.annotate("", xy=(R0 * np.sin(beta), R0 * np.cos(beta)), xytext=(0, 0), arrowprops=dict(arrowstyle="->", color="r"))
        ax.text(R0 * np.sin(beta), R0 * np.cos(beta), "unbalance", color="r", fontsize=7)
        ax.set_aspect("equal")
        ax.invert_yaxis()
        ax.set_xlabel("y (um)")
        ax.set_ylabel("x, down (um)")
        ax.set_title(f"{r.shaft_speed_rpm[i]:,.0f} RPM")
        ax.legend(fontsize=7, loc="upper right")
    return fig


def _finite_mid_plane(fp, film, theta):
    """Mid-plane pressure (Pa abs) of a finite film, from its reference solver, at the film state
    ``film`` = (eps, V (1/s), lambda, alpha (rad)) the run's own film outputs give at a step."""
    from .builders import reynolds
    from .film import dispatch, packing

    eps, V, lam, alpha, phi = film
    C, L, mu = (fp[k] for k in (dispatch.P_C, dispatch.P_L, dispatch.P_MU))
    sol = reynolds.solve(eps, alpha, lam, packing.film_length_ratio(fp), reynolds.Grid(256, 32))
    psi = np.append(sol.psi, sol.psi[0] + 2.0 * np.pi)
    mid = np.append(sol.pressure[:, 0], sol.pressure[0, 0])
    return fp[dispatch.P_PA] + 1.5 * mu * L * L * V / (C * C) * np.interp((theta - phi) % (2.0 * np.pi), psi, mid)


def pressure_profiles(r, rpms, axes=None):
    """Mid-plane pressure (MPa abs) around each film at the accepted step nearest each speed (RPM): the
    short film's closed form, or for finite films their reference solver's field (section 8)."""
    from dataclasses import replace
    from .film import packing, quadrature

    fig, axes = axes_row(axes, len(rpms), (4.2 * len(rpms), 4.0))
    g = r.geometry
    finite = r.case.options.film_model == "finite"
    fi, fo = packing.frb_films(g, replace(r.case.options, film_model="short"))
    rpm_step = r.step_shaft_speed_rpm
    for ax, rpm in zip(axes, rpms):
        # the accepted step nearest the speed: its velocities are what the integrator's error control holds
        i = min(int(np.searchsorted(rpm_step, rpm)), len(rpm_step) - 1)
        y = {k: r.state(k, at="steps")[i] for k in ("x_s", "y_s", "x_r", "y_r", "vx_s", "vy_s", "vx_r", "vy_r", "w_r")}
        ws = rpm_step[i] * 2.0 * np.pi / 60.0
        inner = (y["x_s"] - y["x_r"], y["y_s"] - y["y_r"], y["vx_s"] - y["vx_r"], y["vy_s"] - y["vy_r"], ws, y["w_r"])
        outer = (y["x_r"], y["y_r"], y["vx_r"], y["vy_r"], y["w_r"], 0.0)
        for name, fp, st in (("inner", fi, inner), ("outer", fo, outer)):
            th = np.linspace(0.0, 2 * np.pi, 361)
            st = [float(v) for v in st]
            if finite:  # the film's state from the run's own film outputs (no film kernel compiled here)
                film = [float(r.film(name, q)[i]) for q in ("eps", "squeeze_wedge_speed_1_s", "lam", "alpha_rad")]
                p = _finite_mid_plane(fp, (*film, math.atan2(st[1], st[0])), th)
            else:
                p = quadrature.pressure_field(fp, *st, th, 0.0)
            ax.plot(np.degrees(th), p / 1e6, label=f"{name} film")
        ax.set_xlabel("angle from x (deg)")
        ax.set_ylabel("pressure at mid-plane (MPa abs)")
        ax.set_title(f"{rpm_step[i]:,.0f} RPM")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    return fig


def thermal_runup(r, axes=None):
    """A thermal run-up: the films' and the ring's mean temperatures (C) and the films' power loss (W)
    against shaft speed (at the output times; the temperatures are states)."""
    fig, (a1, a2) = axes_row(axes, 2, (12.0, 4.5))
    rpm = r.shaft_speed_rpm
    curves(
        rpm,
        [
            ("inner film", lambda: r.thermal("inner", "temperature_c")),
            ("outer film", lambda: r.thermal("outer", "temperature_c")),
            ("ring", lambda: r.thermal("ring", "temperature_c")),
        ],
        "temperature (C)",
        "mean temperatures",
        a1,
    )
    a1.axhline(r.thermal_data.oil_supply_temperature_c, color="k", lw=0.8, ls=":")
    curves(
        rpm,
        [("inner film", lambda: r.thermal("inner", "power_loss_w")), ("outer film", lambda: r.thermal("outer", "power_loss_w"))],
        "power loss (W)",
        "viscous power loss",
        a2,
    )
    fig.tight_layout()
    return fig
