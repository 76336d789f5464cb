"""Whirl tracking: frequency lines across a waterfall, which body they belong to, and jumps.

1. **Peaks** in each block: local maxima of the amplitude above ``rel_threshold`` times the
   largest amplitude of the whole waterfall and above ``floor_factor`` times the block's median
   (its noise floor), and resolved: at least ``min_bins`` frequency bins (1 / t_block each) from
   zero frequency and from any stronger peak (RESOLUTION_BINS = 2: the half-width of the Hann
   window's main lobe, inside which two components are not separated; below it a "whirl" is the
   leakage of the slowly drifting static position, or a shoulder of a stronger line).
   Frequency and amplitude are interpolated from the largest bin and its larger
   neighbour with the Hann window's own shape (:func:`find_peaks`: exact for a steady tone; a
   line that sweeps within the block reads slightly low, by its smear).
2. **Lines**: peaks are linked from block to block by their ratio to the shaft speed (a whirl
   line keeps its whirl ratio WR = f / f_shaft [4.7] nearly constant while the speed sweeps):
   each peak joins the line whose last ratio is nearest, within ``ratio_tol`` and a gap of at
   most ``max_gap`` blocks, strongest peaks first; others start new lines. Lines with fewer than
   ``min_blocks`` blocks are dropped as noise.
3. **Kinds**: "synchronous" (WR within ``sync_tol`` of 1: unbalance response), "harmonic" (near
   2, 3), else "subsynchronous". A subsynchronous line is labelled by the body that whirls: the
   signals of the ring in the housing and of the shaft relative to the ring are compared at the
   line's frequencies; "ring in housing" (the thesis's whirl 1) where the ring's amplitude is
   larger, "shaft in ring" (whirl 2) where the relative motion's is.
4. **Jumps**: speeds where a subsynchronous line appears or vanishes inside the run (not at its
   ends, and not where it only becomes resolvable: :func:`onset_at_resolution_limit`),
   or where the strongest subsynchronous line changes from one body to the other (the mode
   shape changes). Events closer than ``merge_rpm`` are one jump, at the mean of their speeds;
   an appearance or disappearance is placed half-way between the last block without the line and
   the first with it. Where a line goes on but its mode or film changes (a line split into
   segments: :func:`frbfast.analysis.modes.label_lines`) the event says so ("cylindrical outer-film
   whirl -> conical outer-film whirl") and is a "mode change", not a jump, unless a jump falls
   there too: each event has its ``kind``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

RESOLUTION_BINS = 2.0  # a peak is a line only this many bins from 0 Hz and from stronger peaks
RING_IN_HOUSING = "ring in housing"
SHAFT_IN_RING = "shaft in ring"
FILM_OF_BODY = {RING_IN_HOUSING: "outer", SHAFT_IN_RING: "inner"}  # the film whose whirl a body's line is


@dataclass
class Line:
    """One tracked frequency line: per block index, speed (RPM), frequency (Hz), whirl ratio,
    amplitude; kind and body (see module doc)."""

    blocks: list = field(default_factory=list)
    rpm: list = field(default_factory=list)
    freq_hz: list = field(default_factory=list)
    ratio: list = field(default_factory=list)
    amplitude: list = field(default_factory=list)
    kind: str = ""
    body: str = ""
    mode: str = ""  # rotor on several FRBs: cylindrical, conical, mixed (analysis.modes)
    journal_phase_deg: float = None
    track: int = -1  # a segment of a tracked line split where its mode or film changes: the line's
    follows: str = ""  # index, what the segment before it was ("cylindrical outer-film"), and
    continues: bool = False  # whether another segment follows it
    mode_note: str = ""  # why a subsynchronous line has no mode

    def add(self, i, rpm, f, r, a):
        self.blocks.append(i)
        self.rpm.append(rpm)
        self.freq_hz.append(f)
        self.ratio.append(r)
        self.amplitude.append(a)

    def ratio_at(self, rpm):
        """Whirl ratio at a speed inside the line's range (linear in RPM), else None."""
        if not (self.rpm[0] <= rpm <= self.rpm[-1]):
            return None
        return float(np.interp(rpm, self.rpm, self.ratio))

    def as_dict(self):
        d = {
            "kind": self.kind,
            "body": self.body,
            "rpm_start": float(self.rpm[0]),
            "rpm_end": float(self.rpm[-1]),
            "n_blocks": len(self.blocks),
            "whirl_ratio_min": float(np.min(self.ratio)),
            "whirl_ratio_max": float(np.max(self.ratio)),
            "whirl_ratio_median": float(np.median(self.ratio)),
            "amplitude_max": float(np.max(self.amplitude)),
        }
        if self.kind == "subsynchronous":  # its film, and its mode or why it has none
            d.update(film=FILM_OF_BODY.get(self.body), mode=self.mode or None, journal_phase_deg=self.journal_phase_deg)
            if not self.mode:
                d["mode_note"] = self.mode_note or "no mode: a rotor mode needs the phase of two FRB journals"
            if self.track >= 0:  # one segment of tracked line number `track`
                d["segment_of_line"] = self.track
            if self.follows:
                d["follows"] = self.follows
        return d


def find_peaks(freq, amp, threshold):
    """Interpolated peaks (frequency, amplitude) of one Hann-windowed spectrum above ``threshold``.

    For a tone at delta bins from the largest bin k, the Hann window's spectrum
    W(x) = sinc(x) / (1 - x^2) gives the neighbour ratio r = a_(k+-1) / a_k = (1 + delta) / (2 - delta),
    so delta = (2 r - 1) / (1 + r) and A = a_k (1 - delta^2) / sinc(delta): exact for one tone
    (bins of 1 / t_block, no zero padding).
    """
    a = np.asarray(amp, float)
    i = np.nonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:]) & (a[1:-1] > threshold))[0] + 1
    out = []
    df = freq[1] - freq[0]
    for k in i:
        side = 1 if a[k + 1] >= a[k - 1] else -1
        r = a[k + side] / a[k]
        d = min(max((2.0 * r - 1.0) / (1.0 + r), 0.0), 0.5)
        out.append((float(freq[k] + side * d * df), float(a[k] * (1.0 - d * d) / np.sinc(d))))
    return out


def resolved(peaks, df, min_bins=RESOLUTION_BINS):
    """The peaks [(f, amplitude)] that the spectrum resolves: at least ``min_bins`` bins of width
    ``df`` (Hz) from zero and from every stronger peak; strongest first."""
    out = []
    for f, a in sorted(peaks, key=lambda p: -p[1]):
        if f >= min_bins * df and all(abs(f - g) >= min_bins * df for g, _ in out):
            out.append((f, a))
    return out


def track(
    wf,
    rel_threshold=0.02,
    floor_factor=8.0,
    ratio_tol=None,
    max_gap=2,
    min_blocks=3,
    max_ratio=3.2,
    sync_tol=0.03,
    min_bins=RESOLUTION_BINS,
):
    """Lines of a waterfall (:class:`frbfast.analysis.spectra.Waterfall`, real signal); only
    peaks the spectrum resolves (:func:`resolved`) take part."""
    top = float(wf.amplitude[:, 1:].max()) if wf.amplitude.size else 0.0
    lines, active = [], []
    for i in range(len(wf.rpm)):
        fs = wf.shaft_hz[i]
        if fs <= 0:
            continue
        a = wf.amplitude[i]
        thr = max(rel_threshold * top, floor_factor * float(np.median(a[1:])))
        tol = ratio_tol if ratio_tol is not None else max(0.03, 1.5 * wf.resolution_hz / fs)
        peaks = [
            (f, amp) for f, amp in resolved(find_peaks(wf.freq_hz, a, thr), wf.resolution_hz, min_bins) if 0 < f <= max_ratio * fs
        ]
        taken = set()
        for f, amp in peaks:
            r = f / fs
            best, dist = None, tol
            for ln in active:
                if id(ln) in taken or i - ln.blocks[-1] > max_gap + 1:
                    continue
                d = abs(ln.ratio[-1] - r)
                if d < dist:
                    best, dist = ln, d
            if best is None:
                best = Line()
                lines.append(best)
                active.append(best)
            best.add(i, float(wf.rpm[i]), float(f), float(r), float(amp))
            taken.add(id(best))
        active = [ln for ln in active if i - ln.blocks[-1] <= max_gap]
    lines = [ln for ln in lines if len(ln.blocks) >= min_blocks]
    for ln in lines:
        med = float(np.median(ln.ratio))
        if abs(med - 1.0) <= sync_tol:
            ln.kind = "synchronous"
        elif med > 1.0 and abs(med - round(med)) <= sync_tol:
            ln.kind = "harmonic"
        else:
            ln.kind = "subsynchronous"
    lines.sort(key=lambda ln: (ln.rpm[0], np.median(ln.ratio)))
    return lines


def label_bodies(lines, wf_ring, wf_relative):
    """Label each subsynchronous line by the body that whirls (module doc, step 3)."""
    for ln in lines:
        if ln.kind != "subsynchronous":
            continue
        idx = np.array(ln.blocks)
        f = np.array(ln.freq_hz)
        ar = np.array([np.interp(f[j], wf_ring.freq_hz, wf_ring.amplitude[b]) for j, b in enumerate(idx)])
        ae = np.array([np.interp(f[j], wf_relative.freq_hz, wf_relative.amplitude[b]) for j, b in enumerate(idx)])
        ln.body = RING_IN_HOUSING if np.median(ar) >= np.median(ae) else SHAFT_IN_RING
    return lines


def jumps(lines, wf, merge_rpm=None, min_rel_amplitude=0.1, name=None):
    """Jump speeds (RPM) with what happened there: a list of dicts
    {"rpm", "events": [...]} (module doc, step 4). Only subsynchronous lines whose largest
    amplitude reaches ``min_rel_amplitude`` of the strongest one's take part (weak lines
    flickering at the detection threshold are not jumps). ``name(line)`` says what a line is
    (default its body; a change of name of the strongest line is a jump)."""
    name = name or (lambda ln: ln.body)
    d = float(np.median(np.diff(wf.rpm))) if len(wf.rpm) > 1 else 0.0
    merge = merge_rpm if merge_rpm is not None else 1.5 * d
    sub = [ln for ln in lines if ln.kind == "subsynchronous"]
    top = max((max(ln.amplitude) for ln in sub), default=0.0)
    sub = [ln for ln in sub if max(ln.amplitude) >= min_rel_amplitude * top]
    first, last = wf.rpm[0], wf.rpm[-1]
    ev = []  # (rpm, words, a frequency jump (True) or a line's mode changing)
    for k, ln in enumerate(sub):
        what = name(ln) or f"line {k}"
        if ln.follows:  # a segment of a line whose mode or film changed: the line goes on
            ev.append(
                (
                    ln.rpm[0] - 0.5 * d,
                    f"{ln.follows} whirl -> {what} whirl (WR {ln.ratio[0]:.3f}, journal phase {ln.journal_phase_deg:+.0f} deg)",
                    False,
                )
            )
        elif ln.blocks[0] > 0 and not onset_at_resolution_limit(ln, wf):
            ev.append((ln.rpm[0] - 0.5 * d, f"{what} whirl appears (WR {ln.ratio[0]:.3f})", True))
        if ln.rpm[-1] < last - 0.5 * d and not ln.continues:
            ev.append((ln.rpm[-1] + 0.5 * d, f"{what} whirl vanishes (WR {ln.ratio[-1]:.3f})", True))
    # the strongest subsynchronous line changes body
    prev, prev_track = None, -1
    for i in range(len(wf.rpm)):
        best, amp = None, 0.0
        for ln in sub:
            if i in ln.blocks:
                a = ln.amplitude[ln.blocks.index(i)]
                if a > amp:
                    best, amp = ln, a
        if best is not None and name(best):
            # not where the new strongest line only now becomes resolvable: which one was
            # stronger before cannot be seen
            unseen_before = i == best.blocks[0] and onset_at_resolution_limit(best, wf)
            same_line = best.track >= 0 and best.track == prev_track  # its own segments: the "->" above
            if prev is not None and name(best) != prev and not unseen_before and not same_line:
                ev.append((wf.rpm[i] - 0.5 * d, f"dominant whirl changes from {prev} to {name(best)}", True))
            prev, prev_track = name(best), best.track
    ev = [e for e in ev if first < e[0] < last]
    ev.sort(key=lambda e: e[0])
    out = []
    for rpm, what, jump in ev:
        if out and rpm - out[-1]["_last"] <= merge:
            out[-1]["_rpms"].append(rpm)
            out[-1]["_last"] = rpm
            out[-1]["events"].append(what)
            out[-1]["_jump"] = out[-1]["_jump"] or jump
        else:
            out.append({"_rpms": [rpm], "_last": rpm, "events": [what], "_jump": jump})
    return [
        {"rpm": float(np.mean(j["_rpms"])), "events": j["events"], "kind": "jump" if j["_jump"] else "mode change"} for j in out
    ]


def onset_at_resolution_limit(line, wf, min_bins=RESOLUTION_BINS):
    """True if a line starts where its frequency first becomes resolvable (within one bin of the
    limit of :func:`resolved`): it was there before, only too slow to see, so its start is no jump."""
    return line.freq_hz[0] < (min_bins + 1.0) * wf.resolution_hz


def whirl_ratios_at(lines, rpm):
    """{body: whirl ratio} of the strongest subsynchronous line of each body at ``rpm``."""
    res = {}
    for body in (RING_IN_HOUSING, SHAFT_IN_RING):
        best, amp = None, -1.0
        for ln in lines:
            if ln.kind != "subsynchronous" or ln.body != body:
                continue
            r = ln.ratio_at(rpm)
            if r is None:
                continue
            a = float(np.interp(rpm, ln.rpm, ln.amplitude))
            if a > amp:
                best, amp = r, a
        res[body] = best
    return res
