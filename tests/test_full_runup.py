"""The whole thesis run-up (0 to 225,000 RPM, 9 s), both cavitation settings, and the literal-thesis
shear jumps: counted, stepped over, and converging as the jump step shrinks."""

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


@pytest.mark.parametrize("cavitation", ["margin", "literal_thesis"])
def test_full_point_mass_runup_reaches_the_end(cavitation, tmp_path, request):
    if cavitation == "literal_thesis":
        r = request.getfixturevalue("literal_thesis_run")
    else:
        case = load_case("point_mass", {"cavitation_margin": 101325.0})
        r = ru.runup(case, dt=1e-4, out=tmp_path / "r", progress=False)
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
def test_default_runup_maxima_are_converged_and_pinned(tmp_path):
    """The maximum inner peak pressure and pressure force of the default run-up agree with the
    same run at rtol 1e-5 within 1 %, and with their golden values."""
    from frbfast.analysis.summary import film_maxima

    default = film_maxima(ru.runup(load_case("point_mass"), out=tmp_path / "d", progress=False))
    tight_case = load_case("point_mass", {"rtol": 1e-5, "atol": 1e-12})
    tight = film_maxima(ru.runup(tight_case, out=tmp_path / "t", progress=False))
    for key in ("peak_pressure_inner_pa", "force_inner_n", "peak_pressure_outer_pa", "force_outer_n"):
        assert default[key]["value"] == pytest.approx(tight[key]["value"], rel=0.01), key
        assert default[key]["rpm"] > 200000.0, key  # at the top speed, not a spike on the way
    assert default["peak_pressure_inner_pa"]["value"] == pytest.approx(GOLDEN_MAX_PEAK_INNER_PA, rel=0.005)
    assert default["force_inner_n"]["value"] == pytest.approx(GOLDEN_MAX_FORCE_INNER_N, rel=0.005)


# Golden values of the point_mass run-up with finite-length films (film_model = "finite", the case's
# Couette torques, rtol 1e-3, the table of builder version 5: L/D 0.25 .. 1.5, the shear integrals over
# the full-film region wherever it lies) and their justification, the same run at rtol 1e-4: max inner
# peak pressure 5.0904 / 5.0941 MPa, max eps_s 0.90459 / 0.90493, jumps at 126,500 and 139,500 RPM in
# both: pinned to 0.5 % (the jumps exactly, on the analysis's 500 RPM grid). These carry the finite
# table's own error too (docs/frb-model.md section 9), which no tolerance study shows: the table of
# builder version 4 (its shear over a band about the mid-plane, L/D 0.4 .. 1.2) gave 5.1642 MPa and jumps
# at 125,500 and 138,500 RPM (its Couette torques were 0.2 to 2.5 % low on this run's states).
GOLDEN_FINITE_MAX_PEAK_INNER_PA = 5.0904e6
GOLDEN_FINITE_MAX_EPS_S = 0.9046
GOLDEN_FINITE_JUMPS_RPM = [126500.0, 139500.0]


@pytest.mark.slow
def test_finite_film_runup_is_pinned(tmp_path):
    from frbfast.analysis import summary

    r = ru.runup(load_case("point_mass", {"film_model": "finite"}), out=tmp_path / "f", progress=False)
    s = summary.analyse(r).summary
    assert s["maxima"]["peak_pressure_inner_pa"]["value"] == pytest.approx(GOLDEN_FINITE_MAX_PEAK_INNER_PA, rel=0.005)
    assert s["maxima"]["eps_s"]["value"] == pytest.approx(GOLDEN_FINITE_MAX_EPS_S, rel=0.005)
    assert s["jump_speeds_rpm"] == GOLDEN_FINITE_JUMPS_RPM
    assert r.meta["finite_tables"][0]["checksum_sha256"]


# Golden values of the turbocharger run-up (8 Craig-Bampton modes, finite-length films: a rotor case's default,
# full torques and the mean wedge; rtol 1e-3) and their justification: the same run at rtol 1e-4, at 16 modes and
# on the full rotor (docs/rotors.md "The turbocharger"): the jumps at 18,000 (the outer-film whirl takes over,
# turning from mixed to conical), 21,500 (the inner-film whirl takes over again) and 28,500 RPM (the outer-film
# whirl vanishes) in all four runs; the inner-film whirl ratio at 1 kHz 0.544412 / 0.544413 / 0.544412 / 0.544412;
# the turbine-side max eps_s 0.76957 / 0.76958 / 0.76957 / 0.76954 and max inner peak pressure 3.3963 / 3.3963 /
# 3.3961 / 3.3962 MPa, the compressor-side max ring speed ratio 0.44793 / 0.44793 / 0.44793 / 0.44796 (8 modes
# at rtol 1e-3 and 1e-4, 16 modes, the full rotor). NOT pinned: where a cylindrical inner-film whirl takes over
# from the conical one near 160,000 RPM (160,167 RPM in three runs, 161,833 at rtol 1e-4: two whirl states
# coexist there and which one a run follows turns on the tolerance), nor the compressor side's peak pressure,
# which peaks there (4.347 / 4.291 / 4.349 / 4.348 MPa). Pinned: the conical inner-film whirl over 8,000 to at
# least 155,000 RPM, the takeover between 155,000 and 170,000 RPM.
GOLDEN_TC_JUMPS_RPM = [18000.0, 21500.0, 28500.0]
GOLDEN_TC_WR_INNER_1KHZ = 0.544412
GOLDEN_TC_TURBINE_EPS_S = 0.76957
GOLDEN_TC_TURBINE_PEAK_INNER_PA = 3.3963e6
GOLDEN_TC_COMPRESSOR_RSR_MAX = 0.44793


@pytest.mark.slow
def test_turbocharger_runup_is_pinned(tmp_path):
    from frbfast.analysis import summary

    r = ru.runup(load_case("turbocharger"), out=tmp_path / "tc", progress=False)
    s = summary.analyse(r).summary
    assert s["film_model"] == "finite"  # a rotor case's default
    assert s["jump_speeds_rpm"][:3] == GOLDEN_TC_JUMPS_RPM
    last = next(j for j in s["jumps"] if j["kind"] == "jump" and j["rpm"] == GOLDEN_TC_JUMPS_RPM[-1])
    assert "outer-film whirl vanishes" in last["events"][0]
    assert s["whirl_ratios"][0]["shaft_in_ring"] == pytest.approx(GOLDEN_TC_WR_INNER_1KHZ, abs=1e-5)
    comp, turb = s["bearings"]
    assert turb["maxima"]["eps_s"]["value"] == pytest.approx(GOLDEN_TC_TURBINE_EPS_S, abs=5e-5)
    assert turb["maxima"]["peak_pressure_inner_pa"]["value"] == pytest.approx(GOLDEN_TC_TURBINE_PEAK_INNER_PA, rel=1e-4)
    assert comp["ring_speed_ratio"]["max"] == pytest.approx(GOLDEN_TC_COMPRESSOR_RSR_MAX, abs=5e-5)
    conical = [
        ln for ln in s["lines"] if ln["kind"] == "subsynchronous" and ln["mode"] == "conical" and ln["body"] == "shaft in ring"
    ]
    assert conical and conical[0]["rpm_start"] <= 8000.0 and conical[0]["rpm_end"] >= 155000.0
    takeover = [j["rpm"] for j in s["jumps"] if j["kind"] == "jump" and j["rpm"] > 100000.0]
    assert len(takeover) <= 1 and all(155000.0 <= x <= 170000.0 for x in takeover)


# Golden values of the thermal run-up (point_mass with the thesis's rounded 5W-30, oil "5W-30-thesis", supplied at
# 90 C, the temperatures as states) and
# their justification: the same run at rtol 1e-4 (frbfast runup --verify), with the temperatures coupled in full
# Newton (n_slow 0), in chunks of 20,000 outputs and with output every 2e-5 s (five runs): the inner film's
# highest temperature 130.904-130.913 C, the outer film's 91.960, the ring's at the end 97.286 C, the ring speed
# ratio 0.1500 .. 0.2537 and the jumps at 98,500 and 113,500 RPM in every run. NOT pinned: the inner film's
# temperature at the end (128.9-129.3 C: it swings by a few kelvin with the whirl, and where in its swing the
# run ends turns on rounding).
GOLDEN_THERMAL_INNER_MAX_C = 130.91
GOLDEN_THERMAL_OUTER_MAX_C = 91.960
GOLDEN_THERMAL_RING_END_C = 97.286
GOLDEN_THERMAL_RSR = (0.1500, 0.2537)
GOLDEN_THERMAL_JUMPS_RPM = [98500.0, 113500.0]


@pytest.mark.slow
def test_thermal_runup_is_pinned(tmp_path):
    from frbfast.analysis import summary

    r = ru.runup(load_case("point_mass", ["oil=5W-30-thesis", "oil_supply_temperature_c=90"]), out=tmp_path / "t", progress=False)
    s = summary.analyse(r).summary
    th = s["thermal"]
    assert th["inner"]["temperature_c"]["max"] == pytest.approx(GOLDEN_THERMAL_INNER_MAX_C, abs=0.02)
    assert th["outer"]["temperature_c"]["max"] == pytest.approx(GOLDEN_THERMAL_OUTER_MAX_C, abs=0.005)
    assert th["ring"]["temperature_c"]["end"] == pytest.approx(GOLDEN_THERMAL_RING_END_C, abs=0.005)
    assert s["ring_speed_ratio"]["min"] == pytest.approx(GOLDEN_THERMAL_RSR[0], abs=5e-4)
    assert s["ring_speed_ratio"]["max"] == pytest.approx(GOLDEN_THERMAL_RSR[1], abs=5e-4)
    assert s["jump_speeds_rpm"] == GOLDEN_THERMAL_JUMPS_RPM
