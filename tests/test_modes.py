"""Mode and film labels of whirl lines on rotors with two FRBs: synthetic orbits of known phase, and
the known modes of a symmetric rotor on two equal springs."""

import math

import numpy as np
import pytest

from frbfast.analysis import modes, spectra, tracking
from frbfast.cases import build, case_keys, load_case
from frbfast.models import rotor_case

DT = 1e-5
T_BLOCK = 0.05


def _line_and_wf(t, f_hz, n_blocks=5):
    centres = np.linspace(0.1, t[-1] - 0.1, n_blocks)
    wf = spectra.Waterfall(
        rpm=np.arange(n_blocks) * 1000.0,
        t_centre=centres,
        shaft_hz=np.full(n_blocks, 3 * f_hz),
        freq_hz=np.zeros(1),
        amplitude=np.zeros((n_blocks, 1)),
        t_block=T_BLOCK,
    )
    ln = tracking.Line(kind="subsynchronous")
    for b in range(n_blocks):
        ln.add(b, wf.rpm[b], f_hz, 1 / 3, 1.0)
    return ln, wf


@pytest.mark.parametrize(
    "phase_deg, mode",
    [
        (0.0, "cylindrical"),
        (25.0, "cylindrical"),
        (-40.0, "cylindrical"),
        (180.0, "conical"),
        (-150.0, "conical"),
        (135.0, "conical"),
        (90.0, "mixed"),
        (-100.0, "mixed"),
    ],
)
@pytest.mark.parametrize("film", ["inner", "outer"])
def test_synthetic_orbits_of_known_phase_get_their_mode_and_film(phase_deg, mode, film):
    """Journals whirl forward at 300 Hz, journal 2 ``phase_deg`` ahead of journal 1, unequal in size,
    over a synchronous component at 900 Hz and noise; the rings follow with 30 % of the journal's
    orbit (inner film whirls: the journal moves in its ring) or 90 % (outer: the ring carries it)."""
    rng = np.random.default_rng(1)
    t = np.arange(0.0, 0.6, DT)
    f = 300.0
    base = np.exp(2j * np.pi * f * t)
    j1 = 1e-6 * base + 0.5e-6 * np.exp(2j * np.pi * 900.0 * t)
    j2 = 0.6e-6 * base * np.exp(1j * math.radians(phase_deg)) + 0.5e-6 * np.exp(2j * np.pi * 900.0 * t + 1.0)
    share = 0.3 if film == "inner" else 0.9
    r1, r2 = share * 1e-6 * base, share * 0.6e-6 * base * np.exp(1j * math.radians(phase_deg))
    noise = lambda: 1e-8 * (rng.standard_normal(t.size) + 1j * rng.standard_normal(t.size))
    ln, wf = _line_and_wf(t, f)
    modes.label_lines([ln], wf, t, [j1 + noise(), j2 + noise()], [r1 + noise(), r2 + noise()])
    assert ln.mode == mode
    assert modes.FILM_OF_BODY[ln.body] == film
    off = (ln.journal_phase_deg - phase_deg + 180.0) % 360.0 - 180.0  # on the circle: 180 = -180
    assert abs(off) < 1.0
    assert modes.describe(ln) == f"{mode} {film}-film"


def test_the_circular_mean_phase_does_not_average_180_and_minus_180_to_zero():
    assert abs(modes._circular_mean_deg(np.array([179.0, -179.0]), np.array([1.0, 1.0]))) == pytest.approx(180.0)


def test_the_known_modes_of_a_symmetric_rotor_on_two_equal_springs():
    """A uniform shaft on two equal springs placed symmetrically: its lowest pair of modes is the
    cylindrical bounce (journals in phase), the next the conical rock (in anti-phase), by symmetry;
    their shapes, whirled forward, are classified so."""
    keys = case_keys(load_case("turbocharger"))
    keys.update(shaft=[[0.1, 4e-3]], disks=[], frbs=[{"name": "a", "z": 0.02}, {"name": "b", "z": 0.08}], n_modes=0)
    spec = build("symmetric", keys)
    rot = rotor_case.assemble(spec)
    k = np.zeros((rot.n, rot.n))
    for ix, iy in rot.bearings:
        k[ix, ix] = k[iy, iy] = 2e5  # soft springs: the rigid-body modes come first
    f, _, _, vec = rot.modes(0.0, K_extra=k)
    (a1, _), (a2, _) = rot.bearings
    t = np.arange(0.0, 0.6, DT)
    found = []
    for m in range(0, 4, 2):  # x and y planes pair up: one of each pair
        v = vec[:, m]
        v = v / v[np.argmax(np.abs(v))]
        shape = (v[a1].real + v[rot.bearings[0][1]].real, v[a2].real + v[rot.bearings[1][1]].real)
        z = [s * 1e-6 * np.exp(2j * np.pi * 300.0 * t) for s in shape]
        ln, wf = _line_and_wf(t, 300.0)
        modes.label_lines([ln], wf, t, z, [0.2 * x for x in z])
        found.append(ln.mode)
    assert f[0] < f[2] < f[4]
    assert found == ["cylindrical", "conical"]


def test_a_line_whose_phase_turns_through_90_degrees_is_split_where_its_mode_changes():
    """Journal 2's phase against journal 1 turns from 20 to 160 degrees along a sweep of 15 blocks: the
    line is split into a cylindrical, a mixed and a conical segment, each where its blocks' phase says,
    and the jumps name each change as a mode change (the line goes on: nothing appears or vanishes)."""
    t = np.arange(0.0, 1.6, DT)
    f = 300.0
    n_blocks = 15
    phase = np.radians(20.0 + 140.0 * t / t[-1])
    base = np.exp(2j * np.pi * f * t)
    j1, j2 = 1e-6 * base, 0.8e-6 * base * np.exp(1j * phase)
    ln, wf = _line_and_wf(t, f, n_blocks)
    lines = modes.label_lines([ln], wf, t, [j1, j2], [0.3 * j1, 0.3 * j2])
    assert [s.mode for s in lines] == ["cylindrical", "mixed", "conical"]
    assert all(modes.FILM_OF_BODY[s.body] == "inner" for s in lines)
    assert sum(len(s.blocks) for s in lines) == n_blocks and all(s.track == 0 for s in lines)
    for s in lines:  # each block's own phase lies in its segment's band (one block of slack)
        ph = np.degrees(np.interp(wf.t_centre[s.blocks], t, phase))
        assert {modes.mode_of_phase(p) for p in ph[1:-1]} <= {s.mode}
    assert [s.follows for s in lines] == ["", "cylindrical inner-film", "mixed inner-film"]
    assert [s.continues for s in lines] == [True, True, False]
    js = tracking.jumps(lines, wf, name=modes.describe)
    assert [j["kind"] for j in js] == ["mode change", "mode change"]
    assert js[0]["events"][0].startswith("cylindrical inner-film whirl -> mixed inner-film whirl")
    assert js[1]["events"][0].startswith("mixed inner-film whirl -> conical inner-film whirl")
    d = lines[1].as_dict()
    assert d["film"] == "inner" and d["mode"] == "mixed" and d["follows"] == "cylindrical inner-film"


def test_a_phase_wandering_for_fewer_blocks_than_a_segment_needs_does_not_split_a_line():
    A, B = ("conical", "x"), ("mixed", "x")
    assert modes._runs([A, A, A, B, A, A, A]) == [(A, 0, 7)]
    assert modes._runs([B, A, A, A, A]) == [(A, 0, 5)]
    assert modes._runs([A, A, A, B, B, B]) == [(A, 0, 3), (B, 3, 6)]
    assert modes._runs([A, B]) == [(B, 0, 2)]  # too short for either: one run, the later label


def test_a_single_frb_line_says_why_it_has_no_mode():
    ln = tracking.Line(kind="subsynchronous", body=tracking.SHAFT_IN_RING)
    ln.add(0, 1000.0, 10.0, 0.4, 1.0)
    d = ln.as_dict()
    assert d["film"] == "inner" and d["mode"] is None and "two FRB journals" in d["mode_note"]
