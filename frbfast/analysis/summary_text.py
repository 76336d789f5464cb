"""The summary of a run-up in words: the short table ``frbfast runup`` prints (the numbers are
:func:`frbfast.analysis.summary.analyse`'s)."""

from __future__ import annotations

from .summary import BEARING_KINDS

FILM_MODEL_WORDS = {
    "short": "short films",
    "finite": "finite-length films",
    "short_flux_continuous": "short flux-continuous films",
}
FILM_METHOD_WORDS = {"table": "by table", "exact": "by the exact solver", "rectangle": "by the rectangle rule"}


def film_words(s):
    """The film model and method of a summary in words: "finite-length films, by table"."""
    model = FILM_MODEL_WORDS.get(s.get("film_model", "short"), f"{s.get('film_model')} films")
    return f"{model}, {FILM_METHOD_WORDS.get(s['film'], s['film'])}"


def format_summary(s):
    """A short table for the terminal."""
    kind = s.get("bearing_kind", BEARING_KINDS[False])
    if s.get("outer_ends") == "sealed":
        kind += ", sealed outer-film ends"
    out = [f"run-up of {s['case']!r} ({kind}; {film_words(s)}), {s['rpm_range'][0]:,.0f} .. {s['rpm_range'][1]:,.0f} RPM"]
    js = ", ".join(f"{r:,.0f}" for r in s["jump_speeds_rpm"]) or "none"
    out.append(f"  jump speeds (RPM)            {js}")
    for w in s["whirl_ratios"]:
        f = lambda v: "-" if v is None else f"{v:.3f}"
        out.append(
            f"  whirl ratio at {w['shaft_hz']:g} Hz         ring in housing {f(w['ring_in_housing'])}, "
            f"shaft in ring {f(w['shaft_in_ring'])}"
        )
    mpa = lambda v: "-" if v is None else f"{v / 1e6:.3f}"
    if not s.get("bearings"):  # a rotor on several FRBs: these are per FRB, below
        r = s["ring_speed_ratio"]
        if "pin_torque_nm" in s:
            out.append(f"  ring locked (its spin 0), max pin torque {_pin(s['pin_torque_nm'])}")
        else:
            out.append(f"  ring speed ratio             {_f3(r['min'])} .. {_f3(r['max'])}")
        m = s["maxima"]
        out.append(
            f"  max eps_s / eps_r / eps_s*   {_f3(m['eps_s']['value'])} / {_f3(m['eps_r']['value'])} / "
            f"{_f3(m['eps_s_star']['value'])}"
        )
        out.append(
            f"  max peak pressure in / out   {mpa(m['peak_pressure_inner_pa']['value'])} / "
            f"{mpa(m['peak_pressure_outer_pa']['value'])} MPa (at the integrator's steps)"
        )
    sub = [ln for ln in s["lines"] if ln["kind"] == "subsynchronous"]
    for ln in sub:
        mode = f" {ln['mode']} (journal phase {ln['journal_phase_deg']:+.0f} deg)" if ln.get("mode") else ""
        out.append(
            f"  whirl line {ln['body'] or '?':<16s} {ln['rpm_start']:>9,.0f} .. {ln['rpm_end']:>9,.0f} RPM, "
            f"WR {ln['whirl_ratio_min']:.3f} .. {ln['whirl_ratio_max']:.3f}, max {ln['amplitude_max']:.3g} um"
            f"{mode}"
        )
    if s.get("thermal"):
        th = s["thermal"]
        tc = lambda b: th[b]["temperature_c"]
        out.append(
            f"  temperatures (C), end / max   inner film {tc('inner')['end']:.1f} / {tc('inner')['max']:.1f}, "
            f"outer film {tc('outer')['end']:.1f} / {tc('outer')['max']:.1f}, ring {tc('ring')['end']:.1f} "
            f"(oil {th['oil']['name']} supplied at {th['oil_supply_temperature_c']:g} C)"
        )
        out.append(
            f"  power loss at the end (W)    inner {th['inner']['power_loss_w']['end']:.3g}, "
            f"outer {th['outer']['power_loss_w']['end']:.3g}"
        )
    for j in s["jumps"] if s.get("bearings") else ():
        what = "jump" if j.get("kind", "jump") == "jump" else "mode change"
        out.append(f"  {what} at {j['rpm']:>9,.0f} RPM: " + "; ".join(j["events"]))
    for b in s.get("bearings", ()):
        r, m = b["ring_speed_ratio"], b["maxima"]
        ring = (
            f"ring locked, max pin torque {_pin(b['pin_torque_nm'])}"
            if "pin_torque_nm" in b
            else f"ring speed ratio {_f3(r['min'])} .. {_f3(r['max'])}"
        )
        out.append(
            f"  FRB {b['frb']} ({b['name']}): {ring}, max eps_s / "
            f"eps_r / eps_s* {_f3(m['eps_s']['value'])} / {_f3(m['eps_r']['value'])} / "
            f"{_f3(m['eps_s_star']['value'])}, peak pressure in / out {mpa(m['peak_pressure_inner_pa']['value'])}"
            f" / {mpa(m['peak_pressure_outer_pa']['value'])} MPa"
        )
        if b.get("thermal"):
            tc = lambda w: b["thermal"][w]["temperature_c"]
            out.append(
                f"  FRB {b['frb']} temperatures (C), end / max: inner film {tc('inner')['end']:.1f} / "
                f"{tc('inner')['max']:.1f}, outer film {tc('outer')['end']:.1f} / {tc('outer')['max']:.1f}, "
                f"ring {tc('ring')['end']:.1f}"
            )
    if "verification" in s:
        from .verify import format_verification

        out.append(format_verification(s["verification"]))
    for sk in s.get("not_analysed", []):
        out.append(f"  not analysed: {sk['analysis']}: {sk['why']}")
    for f in s.get("outside_validity", []):
        out.append(f"  OUTSIDE THE MODEL'S VALIDITY: {f['message']}")
    return "\n".join(out)


def _pin(p):
    m = p["max_abs"]
    return "-" if m["value"] is None else f"{m['value']:.3g} N m at {m['rpm']:,.0f} RPM"


def _f3(v):
    return "-" if v is None else f"{v:.3f}"
