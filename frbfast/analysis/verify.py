"""How far a run-up's headline numbers move when the tolerance tightens: its numerical uncertainty.

``runup(case, verify=True)`` (``frbfast runup CASE --verify``) integrates the run a second time at
a tenth of rtol and atol. :func:`compare` takes the summaries of both runs (frbfast.analysis.summary)
and gives, for each headline number, its value, the tight run's value and how far it moved:

    jump_speeds_rpm     each jump of the run with the nearest jump of the tight run (within
                        MATCH_RPM) and the distance; null where the tight run has no such jump
                        (the jump is then not a converged result)
    whirl_ratios        per requested speed and body
    ring_speed_ratio    min and max
    maxima              every maximum of summary["maxima"], with its relative change
    thermal             a thermal run: each body's (inner film, outer film, ring) end and largest
                        temperature (C) with how far it moved (K)

A number that moves by more than the precision it is printed with is not converged at the run's
tolerance; the summary table prints each with its movement (``value +- moved``).
"""

from __future__ import annotations

MATCH_RPM = 10_000.0  # a jump of the tight run this close is taken as the same jump


def _moved(a, b, relative=False):
    if a is None or b is None:
        return None
    d = abs(a - b)
    if relative:
        return d / abs(b) if b else None
    return d


def compare(summary, tight, rtol, rtol_tight):
    """The verification block of a summary: ``summary`` of the run, ``tight`` of the rerun."""
    jumps = []
    tj = list(tight["jump_speeds_rpm"])
    for rpm in summary["jump_speeds_rpm"]:
        near = min(tj, key=lambda x: abs(x - rpm), default=None)
        if near is not None and abs(near - rpm) > MATCH_RPM:
            near = None
        jumps.append({"rpm": rpm, "tight_rpm": near, "moved_rpm": _moved(rpm, near)})
    unmatched = [x for x in tj if all(j["tight_rpm"] != x for j in jumps)]
    ratios = []
    for w, wt in zip(summary["whirl_ratios"], tight["whirl_ratios"]):
        row = {"shaft_hz": w["shaft_hz"]}
        for body in ("ring_in_housing", "shaft_in_ring"):
            row[body] = {"value": w[body], "tight": wt[body], "moved": _moved(w[body], wt[body])}
        ratios.append(row)
    frsr = {
        k: {
            "value": summary["ring_speed_ratio"][k],
            "tight": tight["ring_speed_ratio"][k],
            "moved": _moved(summary["ring_speed_ratio"][k], tight["ring_speed_ratio"][k]),
        }
        for k in ("min", "max")
    }
    maxima = {}
    for k, v in summary["maxima"].items():
        t = tight["maxima"].get(k, {}).get("value")
        maxima[k] = {"value": v["value"], "tight": t, "moved_relative": _moved(v["value"], t, relative=True)}
    out = {
        "rtol": rtol,
        "rtol_tight": rtol_tight,
        "jump_speeds_rpm": jumps,
        "tight_jumps_not_in_run_rpm": unmatched,
        "whirl_ratios": ratios,
        "ring_speed_ratio": frsr,
        "maxima": maxima,
    }
    if summary.get("thermal") and tight.get("thermal"):
        out["thermal"] = {
            b: {
                k: {
                    "value": summary["thermal"][b]["temperature_c"][k],
                    "tight": tight["thermal"][b]["temperature_c"][k],
                    "moved_k": _moved(summary["thermal"][b]["temperature_c"][k], tight["thermal"][b]["temperature_c"][k]),
                }
                for k in ("end", "max")
            }
            for b in ("inner", "outer", "ring")
        }
    return out


def format_verification(v):
    """The verification block as lines of text."""
    out = [f"  verification: the same run at rtol {v['rtol_tight']:.1e} (run: {v['rtol']:.1e}); how far each moves"]
    for j in v["jump_speeds_rpm"]:
        out.append(
            f"    jump {j['rpm']:>9,.0f} RPM   "
            + (
                "not in the tight run"
                if j["tight_rpm"] is None
                else f"+- {j['moved_rpm']:,.0f} RPM (tight {j['tight_rpm']:,.0f})"
            )
        )
    for x in v["tight_jumps_not_in_run_rpm"]:
        out.append(f"    jump {x:>9,.0f} RPM   only in the tight run")
    for w in v["whirl_ratios"]:
        for body in ("ring_in_housing", "shaft_in_ring"):
            b = w[body]
            if b["value"] is None and b["tight"] is None:
                continue
            txt = "absent in one of the runs" if b["moved"] is None else f"{b['value']:.3f} +- {b['moved']:.3f}"
            out.append(f"    whirl ratio at {w['shaft_hz']:g} Hz, {body.replace('_', ' ')}: {txt}")
    for k, m in v["ring_speed_ratio"].items():
        if m["moved"] is not None:
            out.append(f"    ring speed ratio {k}: {m['value']:.4f} +- {m['moved']:.4f}")
    for k, m in v["maxima"].items():
        if m["moved_relative"] is not None:
            out.append(f"    max {k}: {m['value']:.4g} +- {100 * m['moved_relative']:.2g} % (tight {m['tight']:.4g})")
    for b, t in v.get("thermal", {}).items():
        out.append(
            f"    {b} temperature end / max: {t['end']['value']:.2f} +- {t['end']['moved_k']:.2f} / "
            f"{t['max']['value']:.2f} +- {t['max']['moved_k']:.2f} C"
        )
    return "\n".join(out)
