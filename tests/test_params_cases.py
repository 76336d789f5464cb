"""Cases load by name, overrides apply, bad input names the parameter and the allowed range."""

import math
from dataclasses import replace

import pytest

from frbfast import film
from frbfast.cases import BeamCaseSpec, SensitivityStudy, load_case, parse_override
from frbfast.params import FRB, FRBGeometry, ParameterError, PointMassCase, RunSettings, SpeedProfile

GEO = dict(
    R_shaft=3e-3, R_ring_outer=5.5e-3, C_inner=15e-6, C_outer=36e-6, L_inner=4e-3, L_outer=7e-3, mu_inner=12e-3, mu_outer=12e-3
)
FILM = dict(clearance=15e-6, length=4e-3, radius=3e-3, viscosity=12e-3, dx=1e-6, dy=0.0)


def test_a_case_carries_its_run_as_one_record():
    """The run (speed, t_end, tolerances, output interval, film method) is one validated record with its
    defaults written once: a case's keys fill it, with_options changes it by each field's name and leaves
    the bearing alone, and a bad value is refused by the record, naming it."""
    pm = load_case("point_mass")
    assert isinstance(pm.run, RunSettings) and pm.run.rtol == 1e-3 and pm.run.film == "table"
    bare = load_case("point_mass", {"rtol": 2e-4, "film": "exact", "t_end": 0.5})
    assert (bare.run.rtol, bare.run.film, bare.run.duration) == (2e-4, "exact", 0.5)
    assert bare.run.atol == RunSettings.atol and bare.run.output_dt == RunSettings.output_dt
    tight = pm.with_options(rtol=1e-5, drag=False)
    assert tight.run == RunSettings(**{**pm.run.__dict__, "rtol": 1e-5}) and not tight.drag
    assert tight.frb.geometry == pm.frb.geometry and tight.frb.ring == pm.frb.ring and pm.run.rtol == 1e-3
    for bad, words in (({"rtol": 0.5}, "rtol = 0.5"), ({"output_dt": 0.0}, "output_dt = 0"), ({"film": "fd"}, "film")):
        with pytest.raises(ParameterError, match=words):
            RunSettings(pm.run.speed, **bad)
        with pytest.raises(ParameterError, match=words):
            pm.with_options(**bad)
    with pytest.raises(ParameterError, match="expected a frbfast.params.SpeedProfile"):
        RunSettings((0.0, 1.0))


def test_a_case_of_the_required_keys_only_has_every_records_defaults():
    """Each default is written once, in its record's fields: a case given only the keys it needs has the
    records' own defaults (film formulation, ring, shaft, run, drag, gravity), none written again by the
    case reader."""
    from frbfast.cases import point_mass as cpm
    from frbfast.params import FilmOptions, PointMassShaft, Ring

    keys = dict(GEO, m_ring=3.5e-3, I_ring=7e-8, m_shaft=0.02, shaft_speed_rpm=60000.0)
    c = cpm.from_keys("bare", keys)
    assert c.options == FilmOptions() and c.frb.ring == Ring(3.5e-3, 7e-8) and c.shaft == PointMassShaft(0.02)
    assert c.run == RunSettings(c.run.speed) and c.frb.thermal is None
    assert (c.drag, c.gravity) == (PointMassCase.drag, PointMassCase.gravity)


def test_a_case_is_its_bearing_its_shaft_and_its_run():
    """A point-mass case holds one FRB record (geometry, ring, oil), its shaft and its run; with_options
    routes each field by its name to the record that has it, and each record refuses what is not its own."""
    pm = load_case("point_mass")
    assert isinstance(pm.frb, FRB) and pm.frbs == (pm.frb,) and pm.frb.thermal is None
    wide = pm.with_options(geometry=replace(pm.frb.geometry, C_inner=20e-6), rtol=1e-4, drag=False)
    assert wide.frb.geometry.C_inner == 20e-6 and wide.frb.ring == pm.frb.ring and wide.shaft == pm.shaft
    assert wide.run.rtol == 1e-4 and wide.run.speed == pm.run.speed and not wide.drag
    assert pm.frb.geometry.C_inner == 15e-6  # the records are frozen: a change is a new case
    with pytest.raises(ParameterError, match="geometry = .*expected a frbfast.params.FRBGeometry"):
        FRB(pm.frb.ring, pm.frb.ring)
    with pytest.raises(ParameterError, match="frb = .*expected a frbfast.params.FRB"):
        replace(pm, frb=pm.frb.geometry)
    with pytest.raises(ParameterError, match="thermal = 'hot'"):
        pm.with_options(thermal="hot")


def test_bundled_cases_load():
    pm = load_case("point_mass")
    assert isinstance(pm, PointMassCase)
    assert pm.options.wedge == "thesis" and pm.options.cavitation_margin == 101325.0
    assert math.isclose(pm.run.speed.t_end, 9.0)  # 0..225,000 RPM at 25,000 RPM/s
    assert math.isclose(pm.run.speed.w_rad_s[-1], 3750 * 2 * math.pi)
    v = load_case("verification")
    assert v.run.speed.w_rad_s == (4 * math.pi,) and v.run.duration == 4.0
    assert isinstance(load_case("demonstrator"), BeamCaseSpec)
    s = load_case("sensitivity")
    assert isinstance(s, SensitivityStudy) and len(s.variants) == 8
    names = dict(s.variants)
    assert names["larger L_inner"].frb.geometry.L_inner == 7e-3
    assert names["lower mu"].frb.geometry.mu_outer == 3.8e-3


def test_overrides_and_literal_mode():
    c = load_case("point_mass", ["C_inner=20e-6", "cavitation_margin=0.0", "drag=false"])
    assert c.frb.geometry.C_inner == 20e-6 and c.options.cavitation_margin == 0.0 and c.drag is False
    assert parse_override("wedge=mean") == ("wedge", "mean")


def test_user_file_with_base(tmp_path):
    p = tmp_path / "mine.toml"
    p.write_text('base = "point_mass"\nC_outer = 40e-6\nwedge = "mean"\n')
    c = load_case(str(p))
    assert c.frb.geometry.C_outer == 40e-6 and c.options.wedge == "mean" and c.shaft.m_shaft == 35e-3


@pytest.mark.parametrize(
    "key,value,words",
    [
        ("C_iner", 1e-5, ["unknown key 'C_iner'", "did you mean 'C_inner'"]),
        ("C_inner", -1e-5, ["C_inner = -1e-05", "> 0"]),
        ("C_inner", 0.0, ["C_inner = 0.0", "> 0"]),
        ("L_outer", float("nan"), ["L_outer = nan", "finite"]),
        ("C_inner", 1e-3, ["C_inner = 0.001", "much smaller than the radius"]),
        ("R_ring_outer", 3.01e-3, ["R_ring_outer", "R_ring_inner"]),
        ("wedge", "average", ["wedge = 'average'", "'mean'", "'thesis'"]),
        ("m_ring", "heavy", ["m_ring = 'heavy'", "number"]),
    ],
)
def test_bad_case_values_name_the_parameter(key, value, words):
    with pytest.raises(ParameterError) as exc:
        load_case("point_mass", {key: value})
    for w in words:
        assert w in str(exc.value)


def test_bad_film_input():
    with pytest.raises(ParameterError, match=r"eccentricity ratio .* allowed < 1"):
        film.evaluate(**dict(FILM, dx=15e-6))
    with pytest.raises(ParameterError, match="dy = nan"):
        film.evaluate(**dict(FILM, dy=float("nan")))
    with pytest.raises(ParameterError, match="clearance = -1e-05 m: allowed > 0"):
        film.evaluate(**dict(FILM, clearance=-1e-5))
    with pytest.raises(ParameterError, match="cavitation_margin = -1.0 Pa"):
        film.evaluate(**FILM, cavitation_margin=-1.0)
    with pytest.raises(ParameterError, match="method = 'fast'"):
        film.evaluate(**FILM, method="fast")


def test_geometry_and_profile_checks():
    with pytest.raises(ParameterError, match="R_ring_outer"):
        FRBGeometry(**dict(GEO, R_ring_outer=3.0e-3))  # ring inner radius 3.015 mm > outer
    with pytest.raises(ParameterError, match="times must increase"):
        SpeedProfile.table([0.0, 1.0, 1.0], [0, 100, 200])
    with pytest.raises(ParameterError, match="first time"):
        SpeedProfile.table([0.5, 1.0], [0, 100])


def test_speed_profile_angle_is_the_integral_of_speed():
    import numpy as np
    from frbfast.models.point_mass import shaft_speed

    prof = SpeedProfile.table([0.0, 1.0, 3.0], [0.0, 6000.0, 3000.0])
    packed = prof.packed()
    ts = np.linspace(0, 4.0, 4001)
    w = np.array([shaft_speed(packed, t)[0] for t in ts])
    beta = np.array([shaft_speed(packed, t)[2] for t in ts])
    trap = np.concatenate([[0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(ts))])
    assert np.allclose(beta, trap, rtol=1e-9, atol=1e-9)
    assert shaft_speed(packed, 0.5)[1] == pytest.approx(6000 * 2 * math.pi / 60)
