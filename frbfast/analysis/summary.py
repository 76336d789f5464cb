"""The analysis of a run-up result: waterfalls of the three motions, whirl lines, jumps, whirl
ratios at requested speeds, ranges and maxima; and the ``summary.json`` written from it.

Signals: the x displacement (vertical, the direction of gravity) in micrometres of the shaft
centre, of the ring centre, and of the shaft relative to the ring. The whirl lines are tracked on
the shaft's signal, which carries both whirls (shaft = ring + relative motion), and each
subsynchronous line is labelled by comparing the ring's and the relative signal's amplitudes
(:mod:`frbfast.analysis.tracking`).

summary.json keys (SI units unless the name says otherwise):

    case, film, status                  the run
    rpm_range                           [first, last] shaft speed of the waterfall blocks (RPM)
    waterfall                           t_block_s, d_rpm, resolution_hz, min_line_bins, min_line_hz
                                        (the resolution limit of a line), smear_rpm, signal,
                                        amplitude; null when no block fits (see not_analysed)
    lines                               tracked lines: kind (synchronous, harmonic, subsynchronous),
                                        body (ring in housing = whirl 1, shaft in ring = whirl 2),
                                        rpm_start, rpm_end, n_blocks, whirl_ratio_min/max/median,
                                        amplitude_max (um); a subsynchronous one also its film (inner,
                                        outer), its mode (a rotor on several FRBs; else null with
                                        mode_note saying why) and journal_phase_deg, and, where it
                                        goes on from a segment of another mode or film, follows
    jumps                               [{rpm, events, kind}]: where a whirl appears, vanishes or the
                                        dominant whirl changes body (kind "jump"), or where a line goes
                                        on in another mode or film (kind "mode change")
    jump_speeds_rpm                     the jump speeds alone (not the speeds where a line only
                                        changes its mode: those are jumps of kind "mode change")
    whirl_ratios                        [{shaft_hz, rpm, ring_in_housing, shaft_in_ring}] at the
                                        requested speeds (null: no such whirl there)
    ring_speed_ratio                    min, max and the speeds (RPM) where, over rpm_range (0 for a
                                        locked ring)
    bearing_kind                        "floating ring bearing" or "semi-floating ring bearing" (its
                                        ring locked: ring_rotation = "locked")
    outer_ends                          the outer films' ends: "open" or "sealed" (outer_seal_leakage)
    pin_torque_nm                       a locked ring: max_abs {value, rpm} and end, the anti-rotation
                                        pin's torque on the ring at the integrator's steps
    maxima                              eps_s, eps_r, eps_s_star, peak_pressure_inner_pa,
                                        peak_pressure_outer_pa, force_inner_n, force_outer_n:
                                        {value, rpm} over the whole run (eccentricities at the
                                        outputs; film outputs at the integrator's accepted steps)
    verification                        with runup(verify=True): how far each headline number
                                        moves at a tenth of rtol (frbfast.analysis.verify)
    not_analysed                        [{analysis, why}]: analyses that did not apply (a run
                                        shorter than one block, a constant speed)
    outside_validity                    [{kind, film, t_s, rpm, value, message}]: where a run made with
                                        outside_validity="warn" left the film model's validity
                                        (near contact, peak pressure: frbfast.validity); empty otherwise
    stats, wall_time_s                  integrator counters and wall time of the run
    thermal                             a run with thermal films (its case has an oil; a rotor: FRB 1's,
                                        each FRB's in its bearings block): per film
                                        (inner, outer) temperature_c {start, end, max, rpm_of_max},
                                        power_loss_w {max, rpm_of_max, end}, mu_pa_s and
                                        oil_flow_m3_s at the end; ring temperature_c {start, end,
                                        max}; the oil (name, source) and the supply temperature
    bearings                            a rotor on several FRBs: per FRB {frb, name, ring_speed_ratio,
                                        maxima, bearing_kind, pin_torque_nm (locked), lines}: its own
                                        ranges and maxima, and the whirl lines of its own shaft signal
                                        labelled by body

For a rotor on several FRBs the top-level lines are tracked on the probe's signal (a rotor case's
``probe``, else FRB 1's shaft) and each subsynchronous one also carries ``mode`` (cylindrical,
conical, mixed) and ``journal_phase_deg`` (:mod:`frbfast.analysis.modes`); its jumps name mode and film.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np

from ..params import ParameterError
from . import modes, spectra, tracking

UM = 1e6
DEFAULT_WHIRL_HZ = (1000.0,)
BODIES = {"shaft": "shaft centre", "ring": "ring centre", "relative": "shaft relative to ring", "probe": "probe"}


@dataclass
class RunupAnalysis:
    """Waterfalls (dict body -> Waterfall), tracked lines, jumps, whirl ratios and the summary."""

    waterfalls: dict
    lines: list
    jumps: list
    whirl_ratios: list
    summary: dict


def body_signals(result):
    """x displacements (um) of the shaft, the ring and the shaft relative to the ring (at the FRB
    the result is seen at)."""
    xs, xr = result.state("x_s"), result.state("x_r")
    return {"shaft": xs * UM, "ring": xr * UM, "relative": (xs - xr) * UM}


def signals(result):
    """:func:`body_signals`; for a rotor case with a probe (:mod:`frbfast.cases.rotor`) also the
    probe's x displacement ("probe", um)."""
    out = body_signals(result)
    probe = probe_x(result)
    if probe is not None:
        out["probe"] = probe * UM
    return out


def _label(result, body):
    if body == "probe":
        p = result.case.spec.probe
        return f"{p['name']} (z = {p['z'] * 1e3:g} mm)"
    return BODIES[body] + (f" at FRB {result.bearing + 1}" if n_frbs(result) > 1 else "")


def n_frbs(result):
    return len(result.case.frbs)


def probe_x(result):
    """The probe's x displacement (m) along a rotor case's run, or None (no probe in the case)."""
    from ..cases import RotorSpec

    if not isinstance(getattr(result.case, "spec", None), RotorSpec):
        return None
    from ..models import rotor_case

    rows = rotor_case.probe_rows(result.case)
    return result.y[:, : rows.shape[1]] @ rows[0]


def orbits(result):
    """Per FRB the complex orbits x + i y (m) of its journal and of its ring: (journals, rings)."""
    js, rs = [], []
    for k in range(n_frbs(result)):
        b = result.at_bearing(k)
        js.append(b.state("x_s") + 1j * b.state("y_s"))
        rs.append(b.state("x_r") + 1j * b.state("y_r"))
    return js, rs


def analyse(result, t_block=spectra.DEFAULT_T_BLOCK_S, d_rpm=spectra.DEFAULT_D_RPM, whirl_hz=DEFAULT_WHIRL_HZ):
    """Analyse a :class:`frbfast.results.RunupResult` (module doc).

    A run too short for one FFT block, or at constant speed, still gets its ranges, maxima and
    stats; ``summary["not_analysed"]`` then says which analyses did not apply and why (the
    waterfall keys are null and the line lists empty).
    """
    rpm = result.shaft_speed_rpm
    skipped = []
    try:
        span = spectra.resolvable_range(rpm, t_block)
        wfs = {
            k: spectra.waterfall(
                result.t, s, rpm, t_block=t_block, d_rpm=d_rpm, unit="um", label=_label(result, k), rpm_range=span
            )
            for k, s in signals(result).items()
        }
    except ParameterError as exc:
        wfs = {}
        skipped.append({"analysis": "waterfalls, whirl lines, jumps and whirl ratios", "why": str(exc)})
    if wfs:
        wf = wfs.get("probe", wfs["shaft"])
        if n_frbs(result) > 1:  # a rotor on several FRBs: lines by mode and film
            lines = modes.label_lines(tracking.track(wf), wf, result.t, *orbits(result))
            jl = tracking.jumps(lines, wf, name=modes.describe)
        else:
            lines = tracking.label_bodies(tracking.track(wf), wfs["ring"], wfs["relative"])
            for ln in lines:
                ln.mode_note = "one FRB: a rotor mode needs the phase of two FRB journals"
            jl = tracking.jumps(lines, wf)
        lo, hi = float(wf.rpm[0]), float(wf.rpm[-1])
        waterfall = {
            "t_block_s": wf.t_block,
            "d_rpm": d_rpm,
            "resolution_hz": wf.resolution_hz,
            "min_line_bins": tracking.RESOLUTION_BINS,
            "min_line_hz": tracking.RESOLUTION_BINS * wf.resolution_hz,
            "smear_rpm": _smear_rpm(result, wf.t_block),
            "signal": (
                f"x displacement (vertical) at the probe, {_label(result, 'probe')}; shaft, "
                f"ring and relative at FRB {result.bearing + 1}"
                if "probe" in wfs
                else "x displacement (vertical) of shaft, ring and shaft relative to ring"
            ),
            "amplitude": "single-sided peak amplitude, um, Hann window, mean removed",
            "lines_resolved": f"a line is a peak at least {tracking.RESOLUTION_BINS:g} bins "
            f"({tracking.RESOLUTION_BINS * wf.resolution_hz:g} Hz) from 0 Hz and "
            "from every stronger peak",
        }
    else:
        lines, jl, waterfall = [], [], None
        lo, hi = float(np.min(rpm)), float(np.max(rpm))
    ratios = []
    for hz in whirl_hz:
        r = tracking.whirl_ratios_at(lines, 60.0 * hz)
        ratios.append(
            {
                "shaft_hz": float(hz),
                "rpm": 60.0 * hz,
                "ring_in_housing": r[tracking.RING_IN_HOUSING],
                "shaft_in_ring": r[tracking.SHAFT_IN_RING],
            }
        )
    sel = (rpm >= lo) & (rpm <= hi)
    everywhere = np.ones(rpm.size, bool)
    summary = {
        "case": result.case.name,
        "film": result.meta["settings"]["film"],
        "film_model": _film_model(result),
        "bearing_kind": bearing_kind(result),
        "outer_ends": result.meta.get("formulation", {}).get("outer_ends", "open"),
        "status": result.status,
        "rpm_range": [lo, hi],
        "waterfall": waterfall,
        "lines": [ln.as_dict() for ln in lines],
        "jumps": jl,
        "jump_speeds_rpm": [j["rpm"] for j in jl if j.get("kind", "jump") == "jump"],
        "whirl_ratios": ratios,
        "ring_speed_ratio": _range(result.ring_speed_ratio, rpm, sel),
        "maxima": {
            "eps_s": _peak(result.eps_s, rpm, everywhere),
            "eps_r": _peak(result.eps_r, rpm, everywhere),
            "eps_s_star": _peak(result.eps_s_star, rpm, everywhere),
            **film_maxima(result),
        },
        "maxima_where": "over the whole run: eccentricities at the output times, film outputs at the integrator's accepted steps",
        "not_analysed": skipped,
        "outside_validity": list(result.meta.get("outside_validity") or []),
        "stats": result.stats,
        "wall_time_s": result.meta.get("wall_time_s"),
    }
    if result.ring_locked:
        summary["pin_torque_nm"] = pin_torque(result)
    if getattr(result, "is_thermal", False):
        summary["thermal"] = thermal_summary(result)
    if n_frbs(result) > 1:
        summary["bearings"] = [_bearing_block(result, k, wfs, lo, hi, t_block, d_rpm) for k in range(n_frbs(result))]
    if getattr(result, "verification", None) is not None:
        from . import verify

        tight = analyse(result.verification, t_block=t_block, d_rpm=d_rpm, whirl_hz=whirl_hz)
        summary["verification"] = verify.compare(summary, tight.summary, result.case.run.rtol, result.verification.case.run.rtol)
    return RunupAnalysis(waterfalls=wfs, lines=lines, jumps=jl, whirl_ratios=ratios, summary=summary)


def _bearing_block(result, k, wfs, lo, hi, t_block, d_rpm):
    """FRB k's block of a rotor's summary: :func:`bearing_summary` and, where the run has waterfalls,
    the whirl lines of that FRB's own shaft signal labelled by body as for a single FRB (its waterfalls
    join ``wfs`` as shaft_frbK, ring_frbK, relative_frbK; FRB result.bearing's are wfs' own)."""
    rk = result.at_bearing(k)
    block = bearing_summary(rk, lo, hi)
    if wfs:
        if k == result.bearing:
            own = {b: wfs[b] for b in ("shaft", "ring", "relative")}
        else:
            own = {
                b: spectra.waterfall(
                    rk.t, s, rk.shaft_speed_rpm, t_block=t_block, d_rpm=d_rpm, unit="um", label=_label(rk, b), rpm_range=(lo, hi)
                )
                for b, s in body_signals(rk).items()
            }
            wfs.update({f"{b}_frb{k + 1}": w for b, w in own.items()})
        lines = tracking.label_bodies(tracking.track(own["shaft"]), own["ring"], own["relative"])
        for ln in lines:
            ln.mode_note = "this FRB's own signal, by body; the rotor's modes are the top-level lines' (the probe's)"
        block["lines"] = [ln.as_dict() for ln in lines]
    return block


def bearing_summary(result, lo, hi):
    """One FRB's ring speed ratio range (over lo..hi RPM) and maxima (over the run), for a rotor on several."""
    rpm = result.shaft_speed_rpm
    every = np.ones(rpm.size, bool)
    block = {
        "frb": result.bearing + 1,
        "name": _frb_name(result),
        "ring_speed_ratio": _range(result.ring_speed_ratio, rpm, (rpm >= lo) & (rpm <= hi)),
        "maxima": {
            "eps_s": _peak(result.eps_s, rpm, every),
            "eps_r": _peak(result.eps_r, rpm, every),
            "eps_s_star": _peak(result.eps_s_star, rpm, every),
            **film_maxima(result),
        },
        "bearing_kind": BEARING_KINDS[result.ring_locked],
    }
    if result.ring_locked:
        block["pin_torque_nm"] = pin_torque(result)
    if getattr(result, "is_thermal", False):
        block["thermal"] = thermal_summary(result)
    return block


BEARING_KINDS = {False: "floating ring bearing", True: "semi-floating ring bearing"}


def bearing_kind(result):
    """The bearing kind of a run in words: every FRB's, or "floating and semi-floating ring bearings"."""
    kinds = {BEARING_KINDS[result.at_bearing(k).ring_locked] for k in range(n_frbs(result))}
    return kinds.pop() if len(kinds) == 1 else "floating and semi-floating ring bearings"


def pin_torque(result):
    """A locked ring's pin torque (N m) at the integrator's steps: its largest magnitude with its speed
    (RPM), and its value at the end of the run."""
    if result.t_step is None or len(result.t_step) == 0:
        return {"max_abs": {"value": None, "rpm": None}, "end": None}
    t_pin = result.pin_torque_nm
    rpm = result.step_shaft_speed_rpm
    return {"max_abs": _peak(np.abs(t_pin), rpm, np.ones(rpm.size, bool)), "end": float(t_pin[-1])}


def _frb_name(result):
    spec = getattr(result.case, "spec", None)
    frbs = getattr(spec, "frbs", None)
    if frbs and isinstance(frbs[0], dict):
        return frbs[result.bearing]["name"]
    return f"FRB {result.bearing + 1}"


def film_maxima(result, lo_rpm=-np.inf, hi_rpm=np.inf):
    """Maxima of the film outputs (peak pressures in Pa, pressure forces in N) over the
    integrator's accepted steps between two shaft speeds: {name: {value, rpm}}."""
    if result.t_step is None or len(result.t_step) == 0:  # a result made without step points
        return {
            k: {"value": None, "rpm": None}
            for k in ("peak_pressure_inner_pa", "peak_pressure_outer_pa", "force_inner_n", "force_outer_n")
        }
    rpm = result.step_shaft_speed_rpm
    sel = (rpm >= lo_rpm) & (rpm <= hi_rpm)
    out = {}
    for which in ("inner", "outer"):
        out[f"peak_pressure_{which}_pa"] = _peak(result.film(which, "peak_pressure_pa"), rpm, sel)
    for which in ("inner", "outer"):
        out[f"force_{which}_n"] = _peak(result.film(which, "force_n"), rpm, sel)
    return out


def thermal_summary(result):
    """The thermal block of a run with thermal films (module docstring)."""
    rpm = result.shaft_speed_rpm
    th = result.thermal_data

    def temps(v):
        j = int(np.argmax(v))
        return {"start": float(v[0]), "end": float(v[-1]), "max": float(v[j]), "rpm_of_max": float(rpm[j])}

    out = {"oil": {"name": th.oil.name, "source": th.oil.source}, "oil_supply_temperature_c": th.oil_supply_temperature_c}
    for which in ("inner", "outer"):
        pw = result.thermal(which, "power_loss_w")
        j = int(np.argmax(pw))
        out[which] = {
            "temperature_c": temps(result.thermal(which, "temperature_c")),
            "power_loss_w": {"max": float(pw[j]), "rpm_of_max": float(rpm[j]), "end": float(pw[-1])},
            "mu_pa_s_end": float(result.thermal(which, "mu_pa_s")[-1]),
            "oil_flow_m3_s_end": float(result.thermal(which, "oil_flow_m3_s")[-1]),
        }
    out["ring"] = {"temperature_c": temps(result.thermal("ring", "temperature_c"))}
    return out


def _smear_rpm(result, t_block):
    rpm = result.shaft_speed_rpm
    rate = (rpm[-1] - rpm[0]) / (result.t[-1] - result.t[0]) if result.t[-1] > result.t[0] else 0.0
    return float(rate * t_block)


def _range(v, rpm, sel):
    vv = np.where(sel, v, np.nan)
    if not np.any(np.isfinite(vv)):
        return {"min": None, "max": None, "rpm_of_min": None, "rpm_of_max": None}
    i, j = int(np.nanargmin(vv)), int(np.nanargmax(vv))
    return {"min": float(vv[i]), "max": float(vv[j]), "rpm_of_min": float(rpm[i]), "rpm_of_max": float(rpm[j])}


def _peak(v, rpm, sel):
    vv = np.where(sel, v, -np.inf)
    if vv.size == 0 or not np.any(np.isfinite(vv)):
        return {"value": None, "rpm": None}
    i = int(np.argmax(vv))
    return {"value": float(vv[i]), "rpm": float(rpm[i])}


def headline(s):
    """The numbers of a summary an engineer compares two designs by: the bearing kind, the jump speeds,
    each subsynchronous whirl line (body, mode, speed range, whirl ratios, largest amplitude), the largest
    eccentricities and peak pressures, and the ring speed ratio range or, for a locked ring, its pin torque
    (per FRB for a rotor on several)."""

    def one(b):
        m = b["maxima"]
        d = {
            "eps_s_star_max": m["eps_s_star"]["value"],
            "eps_r_max": m["eps_r"]["value"],
            "peak_pressure_inner_pa": m["peak_pressure_inner_pa"]["value"],
            "peak_pressure_outer_pa": m["peak_pressure_outer_pa"]["value"],
        }
        if "pin_torque_nm" in b:
            d["pin_torque_max_nm"] = b["pin_torque_nm"]["max_abs"]["value"]
        else:
            d["ring_speed_ratio"] = [b["ring_speed_ratio"]["min"], b["ring_speed_ratio"]["max"]]
        return d

    lines = [
        {k: ln.get(k) for k in ("body", "mode", "rpm_start", "rpm_end", "whirl_ratio_min", "whirl_ratio_max", "amplitude_max")}
        for ln in s["lines"]
        if ln["kind"] == "subsynchronous"
    ]
    out = {
        "bearing_kind": s.get("bearing_kind"),
        "outer_ends": s.get("outer_ends", "open"),
        "jump_speeds_rpm": s["jump_speeds_rpm"],
        "whirl_lines": lines,
    }
    if s.get("bearings"):
        out["bearings"] = [dict(name=b["name"], **one(b)) for b in s["bearings"]]
    else:
        out.update(one(s))
    return out


def write_summary(analysis, path):
    with open(path, "w") as f:
        json.dump(analysis.summary, f, indent=2)
    return path


def _film_model(result):
    """The film model a run used ("short", "finite", "short_flux_continuous"), from its recorded formulation."""
    form = result.meta.get("formulation", {})
    if "film_model" not in form and form.get("frbs"):
        form = form["frbs"][0]
    return form.get("film_model", "short")
