"""Semi-floating ring bearings: the run-up of a rotor on SFRBs against the same rotor on FRBs
(turbocharger_sfrb against turbocharger, semi_floating_point_mass against point_mass), interleaved in
one process so that the two share the machine's noise, with what each run reads (jumps, whirl lines); and the
cost of sealed damper ends (outer_seal_leakage: the exact solver, the tables carry open ends only) over the first
SEALED_T_END_S of the semi-floating point mass, against its open ends by the table and by the exact solver."""

import os
import tempfile
import time

import frbfast.runup as ru
from frbfast.analysis import summary
from frbfast.cases import load_case

PAIRS = (("turbocharger", "turbocharger_sfrb"), ("point_mass", "semi_floating_point_mass"))
QUICK_T_END_S = 0.1  # --quick: the first 0.1 s of each run-up (the harness, not the figures)
SEALED_T_END_S = 3.0  # the sealed comparison: 0 to 75,000 RPM (exact-solver runs take minutes over the whole run-up)
SEALED_KAPPA = 1.0  # kappa = C^3 / (3 mu L c_s): the seal's pressure equal to the open film's at a centred film
SEALED_RUNS = (
    ("open ends, table", {}, "table"),
    ("open ends, exact", {}, "exact"),
    ("sealed ends (kappa 1), exact", None, "exact"),
)


def _one(name, t_end, overrides=None, film=None):
    case = load_case(name, overrides or None)
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        r = ru.runup(case, film=film, t_end=t_end, out=os.path.join(d, "r"), progress=False)
        wall = time.perf_counter() - t0
        h = summary.headline(summary.analyse(r).summary)
    return wall, float(r.t[-1]), r.stats["accepted"], h


def run(quick=False):
    t_end = QUICK_T_END_S if quick else None
    out = {"pairs": []}
    for frb_name, sfrb_name in PAIRS:
        walls = {frb_name: [], sfrb_name: []}
        rows = {}
        for _ in range(1 if quick else 2):
            for name in (frb_name, sfrb_name):
                wall, sim, steps, h = _one(name, t_end)
                walls[name].append(wall)
                rows[name] = {"simulated_s": sim, "steps": steps, "headline": h}
        for name in walls:
            rows[name]["walls_s"] = walls[name]
            rows[name]["wall_s"] = min(walls[name])  # the faster of the interleaved runs: the least noise
        out["pairs"].append(
            {
                "frb": frb_name,
                "sfrb": sfrb_name,
                "rows": rows,
                "ratio_sfrb_to_frb": rows[sfrb_name]["wall_s"] / rows[frb_name]["wall_s"],
            }
        )
    out["sealed"] = _sealed(QUICK_T_END_S if quick else SEALED_T_END_S)
    return out


def _sealed(t_end):
    """The semi-floating point mass over its first t_end s: open ends (table, exact) and sealed ends (exact)."""
    g = load_case("semi_floating_point_mass").frb.geometry
    cs = g.C_outer**3 / (3.0 * g.mu_outer * g.L_outer * SEALED_KAPPA)
    rows = []
    for label, ov, film in SEALED_RUNS:
        wall, sim, steps, h = _one("semi_floating_point_mass", t_end, {"outer_seal_leakage": cs} if ov is None else ov, film)
        rows.append(
            {
                "run": label,
                "film": film,
                "wall_s": wall,
                "simulated_s": sim,
                "steps": steps,
                "outer_seal_leakage_m2_per_pa_s": cs if ov is None else None,
            }
        )
    return {"case": "semi_floating_point_mass", "t_end_s": t_end, "rows": rows}


def _lines(h):
    return (
        "; ".join(
            f"{ln['mode'] or ''} {ln['body']} {ln['rpm_start']:,.0f}..{ln['rpm_end']:,.0f} "
            f"WR {ln['whirl_ratio_min']:.3f}..{ln['whirl_ratio_max']:.3f}".strip()
            for ln in h["whirl_lines"]
        )
        or "-"
    )


def markdown(res):
    lines = [
        "## Semi-floating ring bearings",
        "",
        'Each rotor on its FRBs and on the same bearings with the rings locked (`ring_rotation = "locked"`), '
        "the whole run-up 0 to 225,000 RPM, the two interleaved in one process (the faster of two runs each; "
        "both runs' walls in results.json):",
        "",
        "| case | bearing | simulated (s) | wall (s) | steps | SFRB / FRB wall | jump speeds (RPM) | subsynchronous lines |",
        "|---|---|---:|---:|---:|---:|---|---|",
    ]
    for p in res["pairs"]:
        fastest = {name: min(p["rows"][name]["walls_s"]) for name in (p["frb"], p["sfrb"])}
        for name in (p["frb"], p["sfrb"]):
            r = p["rows"][name]
            h = r["headline"]
            ratio = f"**{fastest[p['sfrb']] / fastest[p['frb']]:.2f}x**" if name == p["sfrb"] else ""
            lines.append(
                f"| `{name}` | {h['bearing_kind']} | {r['simulated_s']:.3g} | {fastest[name]:.2f} | "
                f"{r['steps']:,} | {ratio} | {', '.join(f'{j:,.0f}' for j in h['jump_speeds_rpm']) or '-'} | "
                f"{_lines(h)} |"
            )
    sd = res.get("sealed")
    if sd:
        base = sd["rows"][0]["wall_s"]
        lines += [
            "",
            f"Sealed damper ends: `{sd['case']}` over its first {sd['t_end_s']:g} s (0 to "
            f"{sd['t_end_s'] * 25000:,.0f} RPM), one run each; a sealed film is evaluated by the exact solver "
            "(the tables carry open ends only):",
            "",
            "| run | film method | wall (s) | steps | wall / open ends by table |",
            "|---|---|---:|---:|---:|",
        ]
        for r in sd["rows"]:
            lines.append(f"| {r['run']} | {r['film']} | {r['wall_s']:.2f} | {r['steps']:,} | {r['wall_s'] / base:.1f}x |")
    return "\n".join(lines)
