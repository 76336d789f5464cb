"""The whole thesis run-up (0 to 225,000 RPM, 9 s), both cavitation settings, and the literal-thesis
shear jumps: counted, stepped over, and converging as the jump step shrinks; the default run-up's maxima
pinned. (The other models' whole run-ups are pinned in test_full_runup_models.py.)"""

import numpy as np
import pytest

import frbfast.runup as ru
from frbfast.cases import load_case


@pytest.fixture(scope="module")
def literal_thesis_run(tmp_path_factory):
    """The whole literal-thesis run-up (no cavitation margin), output every 1e-4 s: solved once for the
    two tests that read it."""
    case = load_case("point_mass", {"cavitation_margin": 0.0})
    return ru.runup(case, dt=1e-4, out=tmp_path_factory.mktemp("literal") / "r", progress=False)


@pytest.fixture(scope="module")
def default_run(tmp_path_factory):
    """The default run-up (a cavitation margin of 1 atm, output every 1e-5 s): solved once for the two
    tests that read it."""
    case = load_case("point_mass")
    assert case.options.cavitation_margin == 101325.0
    return ru.runup(case, out=tmp_path_factory.mktemp("default") / "r", progress=False)


@pytest.mark.parametrize("cavitation", ["margin", "literal_thesis"])
def test_full_point_mass_runup_reaches_the_end(cavitation, request):
    r = request.getfixturevalue("literal_thesis_run" if cavitation == "literal_thesis" else "default_run")
    assert r.case.drag and r.case.run.duration == pytest.approx(9.0)
    assert r.status == "complete" and r.t[-1] == pytest.approx(9.0)
    assert r.shaft_speed_rpm[-1] == pytest.approx(225000.0, rel=1e-6)
    late = r.shaft_speed_rpm > 5000.0
    assert np.all(r.eps_s[late] < 1.0) and np.all(r.eps_r[late] < 1.0)
    rsr = r.ring_speed_ratio[late]
    assert np.all((rsr > 0.05) & (rsr < 0.5))  # the ring turns slower than half the shaft
    if cavitation == "literal_thesis":
        # the shear jumps where a film's squeeze-wedge velocity reverses: counted and stepped over
        assert r.stats["rhs_jumps"] > 1000 and r.stats["jump_steps"] > 0
    else:
        assert r.stats["rhs_jumps"] == 0 and r.stats["jump_steps"] == 0


def test_literal_thesis_jump_steps_keep_the_tolerance(tmp_path, literal_thesis_run):
    """Over 1.0 to 1.5 s (~10^4 shear jumps), the run at the thesis tolerance with the default
    jump step (the whole run-up's first 1.5 s) agrees with a tight run (rtol 1e-4, h_jump 1e-7 s) to
    within rtol of the ring speed ratio (measured: 3e-5; the same within 6e-5 for h_jump from 1e-4 to
    1e-6 s)."""
    assert literal_thesis_run.case.run.rtol == pytest.approx(1e-3) and ru.DEFAULT_H_JUMP > 1e-7
    assert literal_thesis_run.stats["rhs_jumps"] > 5000 and literal_thesis_run.stats["jump_steps"] > 0
    case = load_case("point_mass", {"cavitation_margin": 0.0, "rtol": 1e-4})
    tight = ru.runup(case, t_end=1.5, dt=1e-4, out=tmp_path / "tight", progress=False, h_jump=1e-7)
    assert tight.stats["rhs_jumps"] > 5000 and tight.stats["jump_steps"] > 0
    ref = tight.ring_speed_ratio[10000:]
    default = literal_thesis_run.ring_speed_ratio[10000 : 10000 + ref.size]
    assert np.allclose(literal_thesis_run.t[10000 : 10000 + ref.size], tight.t[10000:])
    assert np.max(np.abs(default - ref)) < 1e-3 * np.nanmax(ref)


# Golden values of the default run-up (point_mass, tables, rtol 1e-3, full Newton) and their
# justification, from `python -m benchmarks runup` (benchmarks/RESULTS.md, "tolerance study"):
# max inner peak pressure 7.036 / 7.04 / 7.045 MPa and inner pressure force 34.10 / 34.09 / 34.11 N
# at rtol 1e-3 / 1e-4 / 1e-5: the default run is within 0.2 % of the converged one, so the golden
# values are pinned to 0.5 %. Before the Newton tolerance of full Newton was tightened (0.03 ->
# 1e-3, radau.newton_tolerance) the default run read 35.96 MPa and 127.3 N at isolated steps.
GOLDEN_MAX_PEAK_INNER_PA = 7.036e6
GOLDEN_MAX_FORCE_INNER_N = 34.10


@pytest.mark.slow
def test_default_runup_maxima_are_converged_and_pinned(tmp_path, default_run):
    """The maximum inner peak pressure and pressure force of the default run-up agree with the
    same run at rtol 1e-5 within 1 %, and with their golden values."""
    from frbfast.analysis.summary import film_maxima

    default = film_maxima(default_run)
    tight_case = load_case("point_mass", {"rtol": 1e-5, "atol": 1e-12})
    tight = film_maxima(ru.runup(tight_case, out=tmp_path / "t", progress=False))
    for key in ("peak_pressure_inner_pa", "force_inner_n", "peak_pressure_outer_pa", "force_outer_n"):
        assert default[key]["value"] == pytest.approx(tight[key]["value"], rel=0.01), key
        assert default[key]["rpm"] > 200000.0, key  # at the top speed, not a spike on the way
    assert default["peak_pressure_inner_pa"]["value"] == pytest.approx(GOLDEN_MAX_PEAK_INNER_PA, rel=0.005)
    assert default["force_inner_n"]["value"] == pytest.approx(GOLDEN_MAX_FORCE_INNER_N, rel=0.005)
