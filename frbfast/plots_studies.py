"""Figures of the studies around a run-up (matplotlib): the Campbell diagram and the rotor's mode shapes
(:mod:`frbfast.linear`), a one-at-a-time sweep's tornado plot (:mod:`frbfast.sweep`) and the steady thermal
state against speed (:func:`frbfast.thermal.sweep`). As in :mod:`frbfast.plots`, every function returns a
``matplotlib.figure.Figure``, draws into the axes given, and writes no file; speeds are shown in RPM.
"""

from __future__ import annotations

import numpy as np

from .plots import axes_row, krpm, new_axes


def campbell(cb, orders=(0.5, 1.0), ax=None):
    """Campbell diagram (:func:`frbfast.linear.campbell`): each tracked branch as a line against
    shaft speed, forward whirl solid, backward dashed, where it is unstable (negative damping)
    red; overdamped film modes (zeta >= OVERDAMPED_ZETA) left out of the lines and listed in the
    title; order lines; linear axes from 0."""
    from .linear import OVERDAMPED_ZETA

    fig, ax = new_axes(ax)
    rpm = cb["rpm"] / 1000
    n_over = 0
    for b in cb["branches"]:
        f = np.where(b["overdamped"], np.nan, b["freq_hz"])
        n_over += int(np.any(b["overdamped"] & np.isfinite(b["freq_hz"])))
        fwd = np.array([d == "forward" for d in b["direction"]])
        for sel, ls in ((fwd, "-"), (~fwd, "--")):
            ax.plot(rpm, np.where(sel, f, np.nan), ls, color="tab:blue", lw=1.2)
            ax.plot(rpm, np.where(sel & (b["zeta"] < 0), f, np.nan), ls, color="tab:red", lw=2.0)
    top = cb["rpm"].max()
    for o in orders:
        ax.plot([0, top / 1000], [0, o * top / 60], "k:" if o != 1 else "k-", lw=0.7)
        ax.text(top / 1000, o * top / 60, f" {o:g}x", fontsize=8, va="center")
    from matplotlib.lines import Line2D

    ax.legend(
        [Line2D([], [], color="tab:blue"), Line2D([], [], color="tab:blue", ls="--"), Line2D([], [], color="tab:red", lw=2)],
        ["forward", "backward", "unstable (zeta < 0)"],
        fontsize=8,
        loc="upper left",
    )
    ax.set_xlim(0, top / 1000)
    ax.set_ylim(0, cb["f_max_hz"])
    ax.set_xlabel("shaft speed (1000 RPM)")
    ax.set_ylabel("damped natural frequency (Hz)")
    ax.set_title(
        f"Campbell diagram, FRBs linearised at each speed\n({n_over} overdamped film branches, "
        f"zeta >= {OVERDAMPED_ZETA:g}, not drawn)",
        fontsize=9,
    )
    ax.grid(alpha=0.3)
    return fig


def mode_shapes(dof, z, freq, dirs, vec, n=4, ax=None):
    """Mode shapes: x displacement along the shaft of the lowest n modes; ``dof`` the physical DOF
    names ("n3.x", ...), ``z`` the node positions (m), ``vec`` the shapes over those DOF."""
    fig, ax = new_axes(ax)
    idx = [(i, int(d.split(".")[0][1:])) for i, d in enumerate(dof) if d.endswith(".x") and d.startswith("n")]
    for k in range(min(n, vec.shape[1])):
        v = vec[:, k]
        zz = [z[node] * 1000 for _, node in idx]
        a = np.array([v[i] for i, _ in idx])
        a = a * np.exp(-1j * np.angle(a[np.argmax(np.abs(a))]))
        a = a.real / max(np.abs(a).max(), 1e-300)
        ax.plot(zz, a, "o-", ms=3, label=f"{freq[k]:.1f} Hz {dirs[k]}")
    ax.set_xlabel("axial position (mm)")
    ax.set_ylabel("x displacement (normalised)")
    ax.set_title("mode shapes")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def tornado(panels, axes=None):
    """Tornado plot of a one-at-a-time sweep (:func:`frbfast.sweep.tornado_panels`): each variant's
    change of each output against the reference run, in percent; one panel per output, each with
    its own variant labels, largest change on top; a variant without a value is listed as
    "no value" with no bar."""
    n_var = max((len(b) for _, _, b in panels), default=0)
    fig, axes = axes_row(axes, len(panels), (3.6 * len(panels), 0.45 * n_var + 1.6))
    for ax, (o, base, bars) in zip(axes, panels):
        ypos = np.arange(len(bars))[::-1]
        vals = [0.0 if c is None else c for _, c in bars]
        ax.barh(ypos, vals, color=["0.8" if c is None else "tab:red" if c < 0 else "tab:blue" for _, c in bars])
        ax.set_yticks(ypos, [n + (" (no value)" if c is None else f" {c:+.1f} %") for n, c in bars], fontsize=7)
        ax.axvline(0, color="k", lw=0.6)
        ax.set_title(f"{o}\n(reference {base:.4g})" if base is not None else f"{o}\n(reference: no value)", fontsize=8)
        ax.set_xlabel("change vs reference (%)", fontsize=8)
    return fig


def thermal_sweep(points, isothermal=None, axes=None):
    """The steady thermal state against shaft speed (:func:`frbfast.thermal.sweep`): ring speed ratio
    (with the isothermal one at the supply temperature's viscosity, if given: a list of
    :class:`frbfast.equilibrium.Equilibrium`), film and ring temperatures (C), power loss per film (W)."""
    fig, (a1, a2, a3) = axes_row(axes, 3, (14.0, 4.5))
    rpm = np.array([p.shaft_speed_rpm for p in points])
    a1.plot(krpm(rpm), [p.ring_speed_ratio for p in points], "o-", label="thermal")
    if isothermal:
        a1.plot(
            krpm(np.array([e.shaft_speed_rpm for e in isothermal])),
            [e.ring_speed_ratio for e in isothermal],
            "s--",
            color="0.4",
            label="isothermal (supply temperature)",
        )
    a1.set(xlabel="shaft speed (kRPM)", ylabel="ring speed ratio w_r / w_s", title="Ring speed ratio", ylim=(0, None))
    a1.legend()
    for key, label in (
        ("temperature_inner_c", "inner film"),
        ("temperature_outer_c", "outer film"),
        ("temperature_ring_c", "ring"),
    ):
        a2.plot(krpm(rpm), [getattr(p, key) for p in points], "o-", label=label)
    a2.axhline(points[0].thermal["oil_supply_temperature_c"], color="k", lw=0.8, ls=":", label="supply")
    a2.set(xlabel="shaft speed (kRPM)", ylabel="temperature (C)", title="Mean temperatures")
    a2.legend()
    a3.plot(krpm(rpm), [p.power_loss_inner_w for p in points], "o-", label="inner film")
    a3.plot(krpm(rpm), [p.power_loss_outer_w for p in points], "o-", label="outer film")
    a3.set(xlabel="shaft speed (kRPM)", ylabel="power loss (W)", title="Power loss")
    a3.legend()
    for a in (a1, a2, a3):
        a.grid(alpha=0.3)
    fig.tight_layout()
    return fig
