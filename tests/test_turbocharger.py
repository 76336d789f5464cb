"""The turbocharger rotor case: its data against hand calculations, the rotor-case builder against
closed-form beam frequencies, the wheels' unbalance phases, its TOML and store round trips."""

import math

import numpy as np
import pytest

from frbfast import linear, params
from frbfast.cases import build, case_keys, from_toml, load_case, to_toml
from frbfast.models import beam, rotor_case

G = 9.81


def _hand_masses(spec):
    """[(mass kg, z of its centre m, transverse inertia about its own centre kg m^2)] of the shaft
    sections (solid cylinders) and the wheels, from the case's numbers alone."""
    parts, z0 = [], 0.0
    for s in spec.shaft:
        length, r = s[0], s[1]
        m = spec.density * math.pi * r * r * length
        parts.append((m, z0 + length / 2, m * (3 * r * r + length * length) / 12))
        z0 += length
    parts += [(d["mass"], d["z"], d["Id"]) for d in spec.disks]
    return parts


def _rigid_modes(rot):
    """Rigid translation along x and rigid tilt in the x-z plane (x = z - 0, ry = 1) over the DOF."""
    tx = np.array([1.0 if d.endswith(".x") else 0.0 for d in rot.dof])
    tilt = np.zeros(rot.n)
    for i, d in enumerate(rot.dof):
        node = int(d.split(".")[0][1:])
        if d.endswith(".x"):
            tilt[i] = rot.z[node]
        elif d.endswith(".ry"):
            tilt[i] = 1.0
    return tx, tilt


def test_the_turbocharger_mass_centre_and_inertia_match_a_hand_calculation():
    spec = load_case("turbocharger")
    rot = rotor_case.assemble(spec)
    parts = _hand_masses(spec)
    m = sum(p[0] for p in parts)
    zc = sum(p[0] * p[1] for p in parts) / m
    i_t = sum(p[2] + p[0] * (p[1] - zc) ** 2 for p in parts)
    tx, tilt = _rigid_modes(rot)
    assert tx @ rot.M @ tx == pytest.approx(m, rel=1e-12)
    assert (tx @ rot.M @ tilt) / m == pytest.approx(zc, rel=1e-12)
    # transverse inertia about the centre: tilt about zc = tilt - zc * translation
    about_c = tilt - zc * tx
    assert about_c @ rot.M @ about_c == pytest.approx(i_t, rel=1e-10)
    assert 0.060 < m < 0.075  # the thesis's rotor: twice its 35 g point mass (table 4.3)


def test_the_static_bearing_loads_match_the_lever_rule():
    spec = load_case("turbocharger")
    parts = _hand_masses(spec)
    z1, z2 = (f["z"] for f in spec.frbs)
    w = sum(p[0] for p in parts) * G
    moment = sum(p[0] * G * (p[1] - z1) for p in parts)
    r2 = moment / (z2 - z1)
    expect = [w - r2, r2]
    for n_modes in (0, 8):
        loads = linear.bearing_static_loads(rotor_case.build(spec, n_modes=n_modes).rotor, G)
        assert loads == pytest.approx(expect, rel=1e-10)


def _uniform(length, radius, frbs, n_el_max):
    keys = case_keys(load_case("turbocharger"))
    keys.update(
        shaft=[[length, radius]], disks=[], frbs=frbs, probe={"name": "end", "z": 0.0}, element_length_max=n_el_max, n_modes=0
    )
    return build("uniform", keys)


def test_free_free_and_pinned_pinned_frequencies_of_a_uniform_shaft_match_the_closed_form():
    """A slender uniform shaft (L/r = 167: rotary inertia moves these modes by < 1e-3) through the
    rotor-case builder: free-free (beta L = 4.7300, 7.8532) and pinned at both ends (beta L = n pi)
    against Euler-Bernoulli, omega = (beta L)^2 sqrt(E I / (rho A L^4))."""
    length, r = 0.5, 3e-3
    spec = _uniform(length, r, [{"name": "a", "z": 0.0}, {"name": "b", "z": length}], length / 40)
    E, rho = spec.youngs_modulus, spec.density
    scale = math.sqrt(E * (math.pi * r**4 / 4) / (rho * math.pi * r * r * length**4)) / (2 * math.pi)
    free = rotor_case.assemble(spec)
    f, _, _, _ = free.modes(0.0)
    elastic = np.unique(np.round(f[f > 1.0], 6))  # the rigid modes sit at 0 Hz; x and y planes pair
    assert elastic[:2] == pytest.approx([4.730040745**2 * scale, 7.853204624**2 * scale], rel=1e-3)
    pinned = rotor_case.assemble(spec, rigid_bearings=True)
    f, _, _, _ = pinned.modes(0.0)
    assert np.unique(np.round(f, 6))[:3] == pytest.approx([(n * math.pi) ** 2 * scale for n in (1, 2, 3)], rel=1e-3)


def test_the_wheels_unbalance_loads_carry_their_phases():
    spec = load_case("turbocharger")
    rot = rotor_case.assemble(spec)
    w, beta = 1000.0, 0.3
    cx, cy = w * w * math.cos(beta), w * w * math.sin(beta)  # no run-up term (w' = 0)
    load = rot.unbalance_x * cx + rot.unbalance_y * cy
    nodes = [rotor_case.mesh(spec)[2](d["z"]) for d in spec.disks]
    for d, node in zip(spec.disks, nodes):
        ix, iy = rot.dof.index(f"n{node}.x"), rot.dof.index(f"n{node}.y")
        a = beta + math.radians(d["unbalance_phase_deg"])
        assert (load[ix], load[iy]) == pytest.approx(
            (d["unbalance_kgm"] * w * w * math.cos(a), d["unbalance_kgm"] * w * w * math.sin(a)), rel=1e-12
        )
    assert np.count_nonzero(load) == 4


def test_the_case_round_trips_through_toml_and_its_overrides_reach_both_frbs():
    spec = load_case("turbocharger")
    assert from_toml("turbocharger", to_toml(case_keys(spec))) == spec
    c = rotor_case.build(load_case("turbocharger", ["C_outer=40e-6"]))
    assert [f.geometry.C_outer for f in c.frbs] == [40e-6, 40e-6]
    own = load_case("turbocharger", {"frbs": [{"name": "a", "z": 36e-3}, {"name": "b", "z": 64e-3, "C_inner": 20e-6}]})
    assert [f.geometry.C_inner for f in own.frb_records()] == [15e-6, 20e-6]


def test_a_rotor_case_runs_finite_films_unless_it_names_another_model(tmp_path):
    """The film model's default by kind of case (cases.point_mass.film_model_of): a rotor case with open ends runs
    finite-length films, every FRB of it; the thesis's cases, point-mass and finite-element, run short films; a
    rotor case that names its model, or seals its dampers (the short film's only), runs that; the stored record
    keeps the model, so a run of an older default reads back as it ran."""
    spec = load_case("turbocharger")
    assert spec.shared.options.film_model == "finite"
    assert rotor_case.build(spec).options.film_model == "finite"  # one formulation, every FRB's
    assert load_case("turbocharger_sfrb").shared.options.film_model == "finite"
    assert load_case("point_mass").options.film_model == "short"
    assert load_case("demonstrator").shared.options.film_model == "short"
    short = load_case("turbocharger", ["film_model=short"])
    assert short.shared.options.film_model == "short"
    sealed = load_case("turbocharger", ["outer_seal_leakage=1e-10"]).shared
    assert (sealed.options.film_model, sealed.run.film) == ("short", "exact")
    assert from_toml("turbocharger", to_toml(case_keys(short))).shared.options.film_model == "short"
    import frbfast.runup as ru

    with pytest.raises(params.ParameterError, match='film_model = "short" for short-bearing films'):
        ru.runup(spec, film="exact", out=tmp_path / "x.zarr", progress=False)
    assert not (tmp_path / "x.zarr").exists()


@pytest.mark.parametrize(
    "change, words",
    [
        ({"disks": [{"name": "c", "z": 0.01, "mass": 0.01, "Iq": 1e-6}]}, "unknown key 'Iq'"),
        ({"frbs": [{"name": "a", "z": 0.2}]}, "frbs[0] z"),
        ({"frbs": [{"name": "a", "z": 0.03}, {"name": "b", "z": 0.03}]}, "same z"),
        ({"frbs": [{"name": "a", "z": 0.03, "C_iner": 1e-5}]}, "unknown key 'C_iner'"),
        ({"frbs": [{"name": "a", "z": 0.03, "rtol": 1e-4}]}, "'rtol' is a run option every FRB shares"),
        ({"frbs": [{"name": "a", "z": 0.03, "oil": "5W-30"}]}, "unknown key 'oil'"),
        ({"shaft": [[0.05, -3e-3]]}, "shaft[0] r_outer"),
        ({"probe": {"z": 1.0}}, "probe z"),
        ({"disks": [{"name": "c", "z": 0.01, "mass": 0.01, "unbalance_phase_deg": 400}]}, "unbalance_phase_deg"),
    ],
)
def test_bad_rotor_input_is_refused_naming_the_key(change, words):
    with pytest.raises(params.ParameterError, match=None) as e:
        load_case("turbocharger", change)
    assert words in str(e.value)


def test_a_turbocharger_run_reads_back_from_its_store(tmp_path):
    import frbfast.runup as ru
    from frbfast import results

    r = ru.runup(load_case("turbocharger"), t_end=0.01, out=tmp_path / "tc.zarr", progress=False)
    back = results.load(tmp_path / "tc.zarr")
    assert back.case.spec == r.case.spec and np.array_equal(back.y, r.y)
    assert back.meta["case_kind"] == "rotor" and len(back.case.frbs) == 2


def test_the_turbocharger_frequencies_match_the_same_rotor_built_independently():
    """The case's rotor (6 mm elements through the rotor-case mesher) against the same rotor assembled
    here directly from the case's numbers on a 0.5 mm mesh: free-free and pinned-at-the-journals
    bending frequencies agree to 1e-3 (cubic Hermite elements converge at h^4)."""
    spec = load_case("turbocharger")
    h = 0.5e-3
    secs = []
    for length, r in spec.shaft:
        n = int(round(length / h))
        secs.append(beam.Section(length, r, density=spec.density, youngs_modulus=spec.youngs_modulus, n_elements=n))
    node = lambda pos: int(round(pos / h))
    disks = [beam.Disk(node(d["z"]), d["mass"], d["Ip"], d["Id"]) for d in spec.disks]
    journals = [node(f["z"]) for f in spec.frbs]
    free = beam.assemble(secs, disks=disks, bearing_nodes=journals)
    pinned = beam.assemble(secs, disks=disks, supports=[beam.Support(j, "hinge") for j in journals])
    for fine, coarse in ((free, rotor_case.assemble(spec)), (pinned, rotor_case.assemble(spec, rigid_bearings=True))):
        a = np.unique(np.round(fine.modes(0.0)[0], 3))
        b = np.unique(np.round(coarse.modes(0.0)[0], 3))
        a, b = a[a > 1.0][:3], b[b > 1.0][:3]
        assert b == pytest.approx(a, rel=1e-3)


def test_a_store_whose_states_are_ordered_otherwise_is_refused(tmp_path):
    """A rotor store from a version with another state order (the rotor's layout changed in session 26)
    is refused by name, not misread."""
    import frbfast.runup as ru
    from frbfast import results, store

    ru.runup(load_case("turbocharger"), t_end=0.002, out=tmp_path / "tc.zarr", progress=False)
    s = store.RunStore.open(tmp_path / "tc.zarr", mode="r+")
    m = s.meta
    names = list(m["state_names"])
    names[12], names[0] = names[0], names[12]
    s.update(state_names=names)
    with pytest.raises(results.StoreError, match="ordered"):
        results.load(tmp_path / "tc.zarr")


def test_a_rotor_summary_has_each_frbs_own_whirl_lines_and_waterfalls(tmp_path):
    """The first 0.6 s of the turbocharger run-up (to 15,000 RPM): per FRB its own lines (labelled by
    body), its waterfalls among the analysis's, the probe's lines labelled by mode."""
    import frbfast.runup as ru
    from frbfast.analysis import summary

    r = ru.runup(load_case("turbocharger"), t_end=0.6, out=tmp_path / "tc.zarr", progress=False)
    a = summary.analyse(r)
    s = a.summary
    assert [b["name"] for b in s["bearings"]] == ["compressor-side FRB", "turbine-side FRB"]
    assert {"probe", "shaft", "ring", "relative", "shaft_frb2", "ring_frb2", "relative_frb2"} <= set(a.waterfalls)
    for b in s["bearings"]:
        sub = [ln for ln in b["lines"] if ln["kind"] == "subsynchronous"]
        assert sub and all(
            ln["body"] in ("ring in housing", "shaft in ring") and ln["mode"] is None and ln["mode_note"] for ln in sub
        )
    top = [ln for ln in s["lines"] if ln["kind"] == "subsynchronous"]
    assert top and all(ln["mode"] in ("cylindrical", "conical", "mixed") for ln in top)


def test_the_compile_command_readies_the_rotor_models(capsys):
    """``frbfast compile rotor thermal_rotor`` (a rotor case's kernels ahead of its first run: a rotor spec, not a
    point-mass case, whose run settings it reads) compiles or loads them and says each is ready."""
    from frbfast.cli import main

    assert main(["compile", "rotor", "thermal_rotor"]) == 0
    out = capsys.readouterr().out
    assert "rotor: ready" in out and "thermal_rotor: ready" in out
