"""The whole thesis run-up (0 to 225,000 RPM, 9 s), both cavitation settings, and the literal-thesis
shear jumps: counted, stepped over, and converging as the jump step shrinks."""

import numpy as np
import pytest

import frbfast.runup as ru
from frbfast.cases import load_case


@pytest.mark.parametrize("cavitation", ["margin", "literal_thesis"])
def test_full_point_mass_runup_reaches_the_end(cavitation, tmp_path):
    case = load_case("point_mass", {"cavitation": cavitation})
    assert case.drag and case.duration == pytest.approx(9.0)
    r = ru.runup(case, dt=1e-4, out=tmp_path / "r", progress=False)
    assert r.status == "complete" and r.t[-1] == pytest.approx(9.0)
    assert r.shaft_speed_rpm[-1] == pytest.approx(225000.0, rel=1e-6)
    late = r.shaft_speed_rpm > 5000.0
    assert np.all(r.eps_s[late] < 1.0) and np.all(r.eps_r[late] < 1.0)
    rsr = r.ring_speed_ratio[late]
    assert np.all((rsr > 0.05) & (rsr < 0.5))           # the ring turns slower than half the shaft
    if cavitation == "literal_thesis":
        # the shear jumps where a film's squeeze-wedge velocity reverses: counted and stepped over
        assert r.stats["rhs_jumps"] > 1000 and r.stats["jump_steps"] > 0
    else:
        assert r.stats["rhs_jumps"] == 0 and r.stats["jump_steps"] == 0


def test_literal_thesis_jump_steps_keep_the_tolerance(tmp_path):
    """Over 1.0 to 1.5 s (~10^4 shear jumps), the run at the thesis tolerance with the default
    jump step agrees with a tight run (rtol 1e-4, h_jump 1e-7 s) to within rtol of the ring speed
    ratio (measured: 3e-5; the same within 6e-5 for h_jump from 1e-4 to 1e-6 s)."""
    runs = {}
    for rtol, hj in ((1e-4, 1e-7), (1e-3, ru.DEFAULT_H_JUMP)):
        case = load_case("point_mass", {"cavitation": "literal_thesis", "rtol": rtol})
        r = ru.runup(case, t_end=1.5, dt=1e-4, out=tmp_path / f"r{rtol:g}", progress=False, h_jump=hj)
        assert r.stats["rhs_jumps"] > 5000 and r.stats["jump_steps"] > 0
        runs[rtol] = r.ring_speed_ratio[10000:]
    ratio = np.nanmax(runs[1e-4])
    assert np.max(np.abs(runs[1e-3] - runs[1e-4])) < 1e-3 * ratio
