"""Which rotor mode a whirl line excites, and which film drives it (a rotor on two or more FRBs).

At a line's frequency f in each waterfall block, the forward-whirl coefficient of an orbit
z(t) = x(t) + i y(t) over the block (Hann window w, mean removed) is

    Z(f) = sum_n w_n (z_n - mean z) exp(-2 pi i f t_n) / sum_n w_n,

for each journal (the shaft's centre at FRB k) and each ring. Then:

- **Mode**: the phase of journal 2 against journal 1, phi = arg(Z_2 / Z_1). The two journals move
  together in a cylindrical (translatory) mode, against each other in a conical (rocking) one:
  |phi| <= 60 degrees "cylindrical", |phi| >= 120 degrees "conical", between them "mixed" (the
  phase is reported either way).
- **Film**: summed over the FRBs, the ring's orbit in its housing (the outer film's whirl, the
  thesis's whirl 1) against the journal's orbit relative to its ring (the inner film's, whirl 2):
  the larger names the film that whirls.

A line whose mode or film changes along it (the phase between the journals turning as the speed
sweeps) is split there into segments, each with its own mode, film, speed range and phase (the
amplitude-weighted circular mean over its blocks); a label must hold for MIN_SEGMENT_BLOCKS blocks
to start a segment (a shorter run joins the segment before it, or after it at the line's start), so
that a phase wandering about a boundary does not chop a line. Each segment after the first
``follows`` the one before (what the jumps report as "cylindrical outer-film whirl -> conical
outer-film whirl"). The mode of a rotor on several FRBs is read from the first two.
"""

from __future__ import annotations

import numpy as np

from . import tracking

CYLINDRICAL = "cylindrical"
CONICAL = "conical"
MIXED = "mixed"
FILM_OF_BODY = tracking.FILM_OF_BODY
MIN_SEGMENT_BLOCKS = 3  # a mode or film must hold this many blocks to start a segment of a line
IN_PHASE_DEG = 60.0  # |phase| up to this: cylindrical
ANTI_PHASE_DEG = 120.0  # |phase| from this: conical


def coefficient(t, z, t_centre, f_hz, t_block):
    """Forward-whirl coefficient Z(f) (module doc) of the orbit ``z`` (complex, at the uniform
    times ``t``) over the block of length ``t_block`` (s) centred on ``t_centre``."""
    dt = t[1] - t[0]
    n = int(round(t_block / dt))
    i0 = max(0, min(int(np.searchsorted(t, t_centre)) - n // 2, t.size - n))
    b = z[i0 : i0 + n]
    w = np.hanning(n + 2)[1:-1]
    e = np.exp(-2j * np.pi * f_hz * t[i0 : i0 + n])
    return complex(np.sum(w * (b - b.mean()) * e) / w.sum())


def mode_of_phase(phase_deg):
    """ "cylindrical", "conical" or "mixed" for the phase (degrees) of journal 2 against journal 1."""
    a = abs((phase_deg + 180.0) % 360.0 - 180.0)
    if a <= IN_PHASE_DEG:
        return CYLINDRICAL
    if a >= ANTI_PHASE_DEG:
        return CONICAL
    return MIXED


def classify_block(journals, rings):
    """(mode, body, phase_deg, weight) from one block's coefficients: ``journals`` and ``rings`` the
    complex coefficients Z of each FRB's journal and ring (module doc)."""
    phase = float(np.degrees(np.angle(journals[1] / journals[0]))) if abs(journals[0]) > 0 else 180.0
    ring = sum(abs(r) for r in rings)
    rel = sum(abs(j - r) for j, r in zip(journals, rings))
    body = tracking.RING_IN_HOUSING if ring >= rel else tracking.SHAFT_IN_RING
    return mode_of_phase(phase), body, phase, float(sum(abs(j) for j in journals))


def label_lines(lines, wf, t, journals, rings):
    """The lines of a waterfall ``wf`` with each subsynchronous one labelled by its mode and film, and
    split into segments where they change (module doc): each carries ``mode``, ``body`` (the film's body,
    as :func:`frbfast.analysis.tracking.label_bodies`), ``journal_phase_deg`` and, for a segment, ``track``
    (the index of the line it is part of), ``follows`` and ``continues``. ``journals``, ``rings``: per FRB
    the complex orbit x + i y (m) at ``t``."""
    if len(journals) < 2:
        raise ValueError("mode labels need at least two FRB journals")
    out = []
    for k, ln in enumerate(lines):
        if ln.kind != "subsynchronous":
            out.append(ln)
            continue
        blocks = []
        for b, f in zip(ln.blocks, ln.freq_hz):
            tc = wf.t_centre[b]
            zj = [coefficient(t, z, tc, f, wf.t_block) for z in journals]
            zr = [coefficient(t, z, tc, f, wf.t_block) for z in rings]
            blocks.append(classify_block(zj, zr))
        out += _segments(ln, k, blocks)
    return out


def _runs(keys):
    """[(key, start, end)] of the equal consecutive keys, runs shorter than MIN_SEGMENT_BLOCKS joined to
    the run before them (the first to the one after it), until every run is long enough or one is left."""
    runs = []
    for i, key in enumerate(keys):
        if runs and runs[-1][0] == key:
            runs[-1][2] = i + 1
        else:
            runs.append([key, i, i + 1])
    while len(runs) > 1:
        short = [j for j, r in enumerate(runs) if r[2] - r[1] < MIN_SEGMENT_BLOCKS]
        if not short:
            break
        j = short[0]
        into = j - 1 if j > 0 else j + 1
        lo, hi = min(runs[j][1], runs[into][1]), max(runs[j][2], runs[into][2])
        runs[into] = [runs[into][0], lo, hi]
        del runs[j]
        merged = [runs[0]]  # neighbours that now carry the same key are one run
        for r in runs[1:]:
            if r[0] == merged[-1][0]:
                merged[-1][2] = r[2]
            else:
                merged.append(r)
        runs = merged
    return [tuple(r) for r in runs]


def _segments(ln, k, blocks):
    """The segments of line ``ln`` (index ``k``) from its blocks' (mode, body, phase, weight)."""
    runs = _runs([(m, b) for m, b, _, _ in blocks])
    segs = []
    for (mode, body), i0, i1 in runs:
        if len(runs) == 1:  # one segment: the line itself, labelled
            s = ln
            s.mode, s.body = mode, body
        else:
            s = tracking.Line(kind=ln.kind, body=body, mode=mode, track=k)
            for i in range(i0, i1):
                s.add(ln.blocks[i], ln.rpm[i], ln.freq_hz[i], ln.ratio[i], ln.amplitude[i])
        s.journal_phase_deg = _circular_mean_deg(
            np.array([blocks[i][2] for i in range(i0, i1)]), np.array([blocks[i][3] for i in range(i0, i1)])
        )
        if segs:
            s.follows = describe(segs[-1])
            segs[-1].continues = True
        segs.append(s)
    return segs


def describe(line):
    """ "conical inner-film" etc.: what a labelled line is, for jumps and summaries."""
    film = FILM_OF_BODY.get(line.body, "")
    return " ".join(x for x in (line.mode, f"{film}-film" if film else "") if x) or line.body


def _circular_mean_deg(phases_deg, w):
    """Weighted mean direction (degrees, -180..180) of angles: 179 and -179 average to 180, not 0."""
    s = np.sum(w * np.exp(1j * np.radians(phases_deg)))
    return float(np.degrees(np.angle(s)))
