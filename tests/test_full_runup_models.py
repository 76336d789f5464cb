"""The whole run-ups of the other models pinned by their golden values (each with the tolerance study
that justifies its precision): the point mass with finite-length films, the turbocharger and the thermal
point mass. (The thesis's own run-up: test_full_runup.py.)"""

import pytest

import frbfast.runup as ru
from frbfast.cases import load_case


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
