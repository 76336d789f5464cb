"""Thermal run-ups: the full point-mass run-up with the films' temperatures as states against the same case
isothermal at the supply temperature's viscosity (interleaved, one process), and what the integrator's
slow-state option (the temperatures left out of full Newton's coupled system) buys."""

import os
import tempfile
import time

import numpy as np

import frbfast.runup as ru
from frbfast.cases import load_case
from frbfast.models import point_mass_thermal

OIL = ["oil=5W-30", "oil_supply_temperature_c=90"]


def _one(case, t_end):
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        r = ru.runup(case, t_end=t_end, out=os.path.join(d, "r"), progress=False)
        wall = time.perf_counter() - t0
        rsr = r.ring_speed_ratio
        row = {
            "wall_s": wall,
            "steps": r.stats["accepted"],
            "jacobians": r.stats["jacobians"],
            "factorisations": r.stats["factorisations"],
            "simulated_s": float(r.t[-1]),
            "rsr_end": float(rsr[-1]),
            "rpm_end": float(r.shaft_speed_rpm[-1]),
        }
        if r.is_thermal:
            row["temperatures_end_c"] = {w: float(r.thermal(w, "temperature_c")[-1]) for w in ("inner", "outer", "ring")}
    return row


QUICK_T_END_S = 0.3  # --quick: the first 0.3 s of each run-up (the harness, not the figures)


def run(quick=False):
    t_end = QUICK_T_END_S if quick else None
    thermal = load_case("point_mass", OIL)
    g = thermal.frb.geometry
    iso = load_case("point_mass", [f"mu_inner={g.mu_inner!r}", f"mu_outer={g.mu_outer!r}"])
    real = point_mass_thermal.n_slow
    rows = {"isothermal": [], "thermal": [], "thermal, temperatures coupled (n_slow 0)": []}
    for case in (iso, thermal):  # warm-up: tables loaded, compiled code from the cache
        _one(case, 0.01)
    try:
        for _ in range(1 if quick else 5):  # interleaved: the three share the machine's noise
            for label in rows:
                point_mass_thermal.n_slow = (lambda case: 0) if "coupled" in label else real
                rows[label].append(_one(iso if label == "isothermal" else thermal, t_end))
    finally:
        point_mass_thermal.n_slow = real
    out = {"n_slow": real(thermal), "rows": {}}
    for label, rs in rows.items():
        walls = sorted(r["wall_s"] for r in rs)
        out["rows"][label] = dict(rs[-1], wall_s=walls[len(walls) // 2], walls_s=[r["wall_s"] for r in rs])
    iso_wall = out["rows"]["isothermal"]["wall_s"]
    for label in rows:
        out["rows"][label]["ratio_to_isothermal"] = out["rows"][label]["wall_s"] / iso_wall
    # the same ratio, repetition by repetition (each pair measured side by side)
    out["ratio_per_repetition"] = [float(t["wall_s"] / i["wall_s"]) for t, i in zip(rows["thermal"], rows["isothermal"])]
    out["ratio_median"] = float(np.median(out["ratio_per_repetition"]))
    if not quick:  # the turbocharger (two thermal FRBs), twice each, interleaved
        from frbfast.models import rotor_case

        tc = {
            "turbocharger isothermal": rotor_case.build(load_case("turbocharger")),
            "turbocharger thermal": rotor_case.build(load_case("turbocharger", OIL)),
        }
        trows = {k: [] for k in tc}
        for _ in range(2):
            for label, case in tc.items():
                trows[label].append(_one(case, None))
        out["turbocharger"] = {}
        for label, rs in trows.items():
            walls = sorted(r["wall_s"] for r in rs)
            out["turbocharger"][label] = dict(rs[-1], wall_s=walls[0], walls_s=[r["wall_s"] for r in rs])
        out["turbocharger_ratio"] = (
            out["turbocharger"]["turbocharger thermal"]["wall_s"] / out["turbocharger"]["turbocharger isothermal"]["wall_s"]
        )
    return out


def markdown(res):
    lines = [
        "## Thermal run-up",
        "",
        "The full `point_mass` run-up (0 to 225,000 RPM, 9 s simulated) with 5W-30 supplied at 90 C "
        "(`--set oil=5W-30 --set oil_supply_temperature_c=90`: the inner film's, the outer film's and the "
        "ring's temperatures as states), against the same case isothermal at the oil's viscosity at 90 C, "
        "and with the temperatures kept in full Newton's coupled system (radau n_slow 0, 24 unknowns "
        "instead of 15); interleaved in one process after a warm-up, median of five repetitions:",
        "",
        "| run | wall (s) | / isothermal | steps | Jacobians | factorisations | ring speed ratio at the end |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for label, r in res["rows"].items():
        lines.append(
            f"| {label} | {r['wall_s']:.2f} | {r['ratio_to_isothermal']:.2f} | {r['steps']:,} | "
            f"{r['jacobians']:,} | {r['factorisations']:,} | {r['rsr_end']:.4f} |"
        )
    t = res["rows"]["thermal"].get("temperatures_end_c", {})
    lines += [
        "",
        f"Thermal over isothermal, pair by pair: {', '.join(f'{x:.2f}' for x in res['ratio_per_repetition'])} "
        f"(median {res['ratio_median']:.2f}). Temperatures at the end (C): "
        + ", ".join(f"{k} {v:.1f}" for k, v in t.items())
        + ". The two runs are different physics (the thermal one's inner film thins as it heats), so their "
        "steps and Newton iterations differ too; the ratio is the cost of a thermal run-up as a user "
        "meets it.",
    ]
    if "turbocharger" in res:
        lines += [
            "",
            "The `turbocharger` run-up (reduced rotor, two FRBs, each with its three temperatures: the "
            "simplified Newton iteration, the temperatures in its systems), isothermal against thermal, "
            "the faster of two interleaved runs each:",
            "",
            "| run | wall (s) | steps | Jacobians |",
            "|---|---:|---:|---:|",
        ]
        for label, r in res["turbocharger"].items():
            lines.append(f"| {label} | {r['wall_s']:.2f} | {r['steps']:,} | {r['jacobians']:,} |")
        lines += ["", f"Thermal over isothermal: {res['turbocharger_ratio']:.2f}."]
    return "\n".join(lines)
