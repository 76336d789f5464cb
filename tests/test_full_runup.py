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


def test_literal_thesis_jumps_converge_with_the_jump_step(tmp_path):
    """Stepping over a jump in a step of h_jump admits an O(h_jump) error: the ring speed ratio
    converges as h_jump shrinks (1.0 to 1.5 s, where ~10^4 jumps occur), and with the default
    1e-6 s it differs from h_jump = 1e-7 s by less than the thesis's rtol of 1e-3."""
    case = load_case("point_mass", {"cavitation": "literal_thesis"})
    rsr = {}
    for hj in (1e-5, 1e-6, 1e-7):
        r = ru.runup(case, t_end=1.5, dt=1e-4, out=tmp_path / f"h{hj:g}", progress=False, h_jump=hj)
        assert r.stats["rhs_jumps"] > 100
        rsr[hj] = r.ring_speed_ratio[10000:]
    e5 = np.max(np.abs(rsr[1e-5] - rsr[1e-7]))
    e6 = np.max(np.abs(rsr[1e-6] - rsr[1e-7]))
    assert e6 < e5 / 2.0
    assert e6 < 1e-3
