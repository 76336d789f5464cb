"""Bad input gets a clear error naming the parameter, before any compiled code runs.

The table below holds the inputs a new user tried that once got a traceback, a silent
acceptance or an unclear message; each must now exit 2 (CLI) or raise ParameterError (API) with a
message that names the parameter. The property tests draw random bad and good values of every
case parameter."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frbfast import params
from frbfast.cases import load_case
from frbfast.cli import main


@pytest.fixture
def a_file(tmp_path):
    f = tmp_path / "plain.txt"
    f.write_text("x")
    return f


def _cli(args, capsys, code=2):
    assert main([str(a) for a in args]) == code
    return capsys.readouterr().err


@pytest.mark.parametrize(
    "cmd", [["runup", "point_mass", "--t-end", "0.01", "--quiet"], ["sweep", "sensitivity"], ["campbell", "demonstrator"]]
)
@pytest.mark.parametrize("where", ["file", "under_file", "uncreatable"])
def test_out_that_cannot_be_a_directory(cmd, where, a_file, capsys):
    out = {"file": a_file, "under_file": a_file / "sub", "uncreatable": "/proc/frbfast-not-here/x"}[where]
    err = _cli(cmd + ["--out", out], capsys)
    assert "--out" in err and "Traceback" not in err


def test_waterfall_out_that_is_a_file(a_file, tmp_path, capsys):
    csv = tmp_path / "s.csv"
    csv.write_text("t,x\n0,1\n1,2\n2,3\n")
    assert "--out" in _cli(["waterfall", csv, "--signal", "x", "--rpm-range", "0", "100", "--out", a_file], capsys)


CLI_TABLE = [
    (["sweep", "sensitivity", "--scheduler", "notanaddress"], "scheduler"),
    (["sweep", "sensitivity", "--workers", "0"], "--workers"),
    (["build-tables", "--check", "--samples", "0"], "--samples"),
    (["build-tables", "--check", "--samples", "-5"], "--samples"),
    (["build-tables", "--grid", "n_theta=abc"], "n_theta"),
    (["build-tables", "--length-ratio", "0.6"], "--length-ratio"),
    (["build-tables", "--film-model", "finite", "--length-ratio", "9"], "--length-ratio"),
    (["build-tables", "--film-model", "finite", "--grid", "n_v=2"], "--grid"),
    (["build-tables", "--film-model", "finite", "--grid", "v_map=cubic"], "v_map = 'cubic'"),
    (["build-tables", "--film-model", "finite", "--grid", "v_end0=0"], "v_end0 = 0.0"),
    (["build-tables", "--film-model", "finite", "--scheduler", "nope"], "scheduler"),
    (["runup", "point_mass", "--set", 'film_model="long"'], "film_model"),
    (["runup", "point_mass", "--set", 'torque="poiseuille"'], "torque"),
    (["campbell", "demonstrator", "--f-max-hz", "-2"], "--f-max-hz"),
    (["campbell", "demonstrator", "--f-max-hz", "0"], "--f-max-hz"),
    (["campbell", "turbocharger", "--rpm-max", "0"], "--rpm-max"),
    (["campbell", "demonstrator", "--set", "timoshenko=no"], "timoshenko"),
    (["campbell", "demonstrator", "--set", "n_modes=2.7"], "n_modes"),
    (["runup", "point_mass", "--set", 'C_inner="15e-6"'], "C_inner"),
    (["runup", "point_mass", "--set", "m_shaft=true"], "m_shaft"),
    (["runup", "point_mass", "--snapshot-rpm", "-100"], "--snapshot-rpm"),
    (["runup", "point_mass", "--snapshot-rpm", "1e9"], "--snapshot-rpm"),
    (["runup", "point_mass", "--dt", "1", "--t-end", "0.5"], "dt"),
    (["runup", "point_mass", "--resume"], "--resume"),
    (["equilibrium", "point_mass", "--rpm", "1000", "--set", "drag=1"], "drag"),
]


@pytest.mark.parametrize("args,name", CLI_TABLE, ids=[" ".join(a[1:]) for a, _ in CLI_TABLE])
def test_cli_refuses_by_name(args, name, capsys):
    err = _cli(args, capsys)
    assert name in err and "Traceback" not in err, err


def test_unreachable_scheduler_is_said_plainly(monkeypatch, capsys):
    from frbfast import cluster

    monkeypatch.setattr(cluster, "SCHEDULER_TIMEOUT_S", 1.0)
    err = _cli(["sweep", "sensitivity", "--scheduler", "tcp://127.0.0.1:1"], capsys, code=1)
    assert "SchedulerError" in err and "tcp://127.0.0.1:1" in err


def test_waterfall_bad_csv(tmp_path, capsys):
    ragged = tmp_path / "ragged.csv"
    ragged.write_text("t,x,rpm\n0,1,100\n1e-3,2\n2e-3,3,300\n")
    assert "line 3" in _cli(["waterfall", ragged, "--signal", "x", "--speed", "rpm"], capsys)
    neg = tmp_path / "neg.csv"
    neg.write_text("t,x,rpm\n" + "".join(f"{i * 1e-3},{math.sin(i)},{-5000 + i}\n" for i in range(200)))
    assert "'rpm'" in _cli(["waterfall", neg, "--signal", "x", "--speed", "rpm"], capsys)


def _api(fn, name):
    with pytest.raises(params.ParameterError) as exc:
        fn()
    assert name in str(exc.value), str(exc.value)


def test_api_refuses_by_name():
    import frbfast.film as film
    import frbfast.runup as ru

    pm = load_case("point_mass")
    kw = dict(clearance=15e-6, length=4e-3, radius=3e-3, viscosity=12e-3)
    _api(lambda: film.evaluate(**kw, dx="abc", dy=0.0), "dx")
    _api(lambda: film.evaluate(**kw, dx=[1e-6, 2e-6], dy=[1e-6, 2e-6, 3e-6]), "shapes")
    _api(lambda: load_case("point_mass", overrides="C_inner=1"), "overrides")
    _api(lambda: ru.runup(pm, dt=1.0, t_end=0.01, progress=False), "dt")
    _api(lambda: ru.runup(pm, h_max=1e-20, t_end=0.01, progress=False), "h_max")
    _api(lambda: ru.runup(pm, chunk=10.5, t_end=0.01, progress=False), "chunk")
    from frbfast.film.packing import pack_film

    _api(lambda: pack_film(15e-6, 4e-3, 3e-3, 12e-3, params.FilmOptions(), n_points=10.5), "n_points")
    _api(lambda: load_case("demonstrator", {"bearing_node": -1}), "bearing_node")
    _api(lambda: load_case("demonstrator", {"segments": [[0.1, "r"]]}), "segments")


# ------------------------------------------------------------------- every case parameter

POSITIVE = [
    "m_shaft",
    "m_ring",
    "I_ring",
    "L_inner",
    "L_outer",
    "C_inner",
    "C_outer",
    "R_shaft",
    "R_ring_outer",
    "mu_inner",
    "mu_outer",
    "output_dt",
    "atol",
    "t_end",
]
NON_NEGATIVE = ["unbalance_kgm", "gravity", "edge_pressure", "cavitation_margin"]
BOOLS = ["drag", "unbalance_tangential"]
CHOICES = {"wedge": ("mean", "thesis"), "shear": ("cavitated", "full_film"), "film": ("table", "exact", "rectangle")}
not_a_number = st.one_of(st.text(max_size=8), st.booleans(), st.lists(st.floats(), max_size=2), st.none())


def _refused(key, value):
    with pytest.raises(params.ParameterError) as exc:
        load_case("point_mass", {key: value})
    assert key in str(exc.value), (key, value, str(exc.value))


@settings(max_examples=150, deadline=None)
@given(
    key=st.sampled_from(POSITIVE),
    value=st.one_of(not_a_number, st.floats(max_value=0.0), st.sampled_from([math.nan, math.inf, -math.inf])),
)
def test_bad_positive_parameters_are_refused(key, value):
    if key == "t_end" and value is None:  # t_end = none: the end of the speed profile
        return
    _refused(key, value)


@settings(max_examples=60, deadline=None)
@given(
    key=st.sampled_from(NON_NEGATIVE),
    value=st.one_of(not_a_number, st.floats(max_value=-1e-300), st.sampled_from([math.nan, math.inf])),
)
def test_bad_non_negative_parameters_are_refused(key, value):
    _refused(key, value)


@settings(max_examples=60, deadline=None)
@given(key=st.sampled_from(BOOLS), value=st.one_of(st.integers(), st.text(max_size=5), st.floats(), st.none()))
def test_booleans_must_be_booleans(key, value):
    _refused(key, value)


@settings(max_examples=60, deadline=None)
@given(key=st.sampled_from(sorted(CHOICES)), value=st.one_of(st.text(max_size=10), st.integers(), st.booleans()))
def test_choices_must_be_one_of_theirs(key, value):
    if value in CHOICES[key]:
        return
    _refused(key, value)


@settings(max_examples=60, deadline=None)
@given(value=st.one_of(not_a_number, st.floats(max_value=1e-14), st.floats(min_value=0.1000001)))
def test_bad_rtol_is_refused(value):
    _refused("rtol", value)


@settings(max_examples=80, deadline=None)
@given(
    factors=st.fixed_dictionaries({k: st.floats(0.9, 1.5) for k in POSITIVE if k != "t_end"}),
    unbalance=st.floats(0.0, 1e-6),
    drag=st.booleans(),
    wedge=st.sampled_from(CHOICES["wedge"]),
)
def test_good_values_are_accepted_as_numbers(factors, unbalance, drag, wedge):
    base = load_case("point_mass")
    from frbfast.cases import case_keys

    keys = case_keys(base)
    over = {k: keys[k] * f for k, f in factors.items()}
    over.update(unbalance_kgm=unbalance, drag=drag, wedge=wedge)
    c = load_case("point_mass", over)
    assert c.frb.geometry.C_inner == pytest.approx(over["C_inner"]) and isinstance(c.frb.geometry.C_inner, float)
    assert c.drag is drag and c.options.wedge == wedge


# ------------------------------------------- what a new user tried: each refused plainly, by name

SAID_PLAINLY = [
    (["runup", "point_mass", "--set", "edge_pressure=0"], "cavitation_margin = 101325.0 Pa exceeds edge_pressure"),
    (["runup", "point_mass", "--set", "shaft_speed_rpm=[2000, 1000]"], "end speed must exceed its start"),
    (["runup", "point_mass", "--set", "C_inner=1e-12"], "C_inner = 1e-12 m: below 5e-07 m"),
    (["runup", "point_mass", "--dt", "-1e-5"], "dt = -1e-05 s: allowed > 0"),
    (["runup", "point_mass", "--t-end", "-3"], "t_end = -3.0 s: allowed > 0"),
    (["runup", "point_mass", "--set", "c_inner=1e-5"], "did you mean 'C_inner'"),
    (["runup", "point_mass", "--out", ""], "--out = '': give a directory path"),
    (["runup", "point_mass", "--set", "base=demonstrator"], "base is read from a case file only"),
    (["runup", "demonstrator", "--set", "m_shaft=5"], "m_shaft is not used by this kind of case"),
    (
        ["runup", "demonstrator", "--set", "element_groups=[]"],
        "element_groups is not used by this kind of case (frbfast meshes a shaft itself, from its segments",
    ),
    (["runup", "turbocharger", "--set", "unbalance_kgm=1e-6"], "unbalance_kgm is not used by this kind of case"),
    (
        ["runup", "point_mass", "--set", "oil=5W-30", "--set", "oil_supply_temperature_c=90", "--set", "mu_inner=0.01"],
        "gives oil = '5W-30' and mu_inner",
    ),
    (["runup", "turbocharger", "--set", "element_length_max=1e-7"], "allowed at most 2,000 elements"),
    (["runup", "point_mass", "--set", "shaft_speed_rpm=[0, 1e9]"], "allowed <= 1,000,000 RPM"),
    (["runup", "point_mass", "--set", "run_up_rpm_per_s=1"], "allowed <= 3600 s"),
    (["runup", "point_mass", "--t-end", "5000"], "t_end = 5000.0 s: allowed <= 3600 s"),
    (["runup", "point_mass", "--set", "shaft_speed_rpm=1000", "--t-end", "3000", "--dt", "1e-9"], "GiB free"),
    (["sweep", "sensitivity", "--fit", "nosuch_output"], "--fit = 'nosuch_output'"),
    (["runup", "point_mass", "--set", "rectangle_points=10000000"], "rectangle_points = 10000000: allowed"),
]


@pytest.mark.parametrize("args,said", SAID_PLAINLY, ids=[" ".join(a[1:]) for a, _ in SAID_PLAINLY])
def test_a_new_users_inputs_are_refused_plainly(args, said, capsys):
    err = _cli(args, capsys)
    assert said in err and "Traceback" not in err and len(err.strip().splitlines()) == 1, err


SWEEP_SPECS = {
    "grid_of_strings": ('[grid]\nC_inner = ["a", "b"]\n', "C_inner = 'a': must be a number"),
    "seed_text": ('[sample]\nseed = "abc"\nC_inner = [1e-5, 2e-5]\n', "sample.seed = 'abc'"),
    "set_text": ('set = "x"\n[grid]\nC_inner = [1e-5]\n', "set = 'x': expected a table"),
    "film_unknown": ('[grid]\nfilm = ["foo"]\n', "film = 'foo'"),
    "t_end_text": ('t_end = "1"\n[grid]\nC_inner = [1e-5]\n', "t_end = '1': must be a number"),
    "sample_text_range": ('[sample]\nC_inner = ["a", "b"]\n', "expected a range [lo, hi]"),
    "too_many_runs": ("[sample]\nn = 20000\nC_inner = [1e-5, 2e-5]\n", "sample.n = 20000"),
}


@pytest.mark.parametrize("name", list(SWEEP_SPECS))
def test_bad_sweep_specs_are_refused_by_name(name, tmp_path, capsys):
    body, said = SWEEP_SPECS[name]
    head, _, tables = body.partition("[")
    spec = tmp_path / "s.toml"
    spec.write_text('[sweep]\nbase = "point_mass"\n' + head + ("[" + tables if tables else ""))
    err = _cli(["sweep", spec, "--out", tmp_path / "o"], capsys)
    assert said in err and "Traceback" not in err, err


def test_files_that_are_not_cases_or_not_text_are_refused_by_name(tmp_path, capsys):
    latin = tmp_path / "latin.toml"
    latin.write_bytes(b"C_inner = 2e-5\n# caf\xe9\n")
    assert "not UTF-8 text" in _cli(["runup", latin], capsys)
    assert "is a directory" in _cli(["runup", tmp_path], capsys)
    both = tmp_path / "both.toml"
    both.write_text('base = "point_mass"\noil = "5W-30"\noil_supply_temperature_c = 90\nmu_inner = 0.01\n')
    assert "gives oil = '5W-30' and mu_inner" in _cli(["runup", both], capsys)
    bom = tmp_path / "bom.toml"
    bom.write_bytes('\ufeffbase = "point_mass"\nC_inner = 2e-5\n'.encode())
    assert load_case(str(bom)).frb.geometry.C_inner == 2e-5  # a byte-order mark is read, not a key


def test_measured_signals_that_are_not_text_or_fall_are_refused_by_name(tmp_path, capsys):
    latin = tmp_path / "latin.csv"
    latin.write_bytes(b"t,x\n0,\xe9\n")
    assert "not UTF-8 text" in _cli(["waterfall", latin, "--signal", "x", "--rpm-range", "0", "100"], capsys)
    down = tmp_path / "down.csv"
    down.write_text("t,x,rpm\n" + "".join(f"{i * 1e-4},{math.sin(i)},{60000 - 5 * i}\n" for i in range(2000)))
    err = _cli(["waterfall", down, "--signal", "x", "--speed", "rpm"], capsys)
    assert "the shaft speed falls from 60000" in err and "run-up" in err
    from frbfast.analysis import measured

    bom = tmp_path / "bom.csv"
    bom.write_bytes("\ufefft,x\n0,1\n1,2\n".encode())
    assert list(measured.read_columns(bom, ["t", "x"])["t"]) == [0.0, 1.0]


def test_api_misuse_is_named():
    import frbfast.film as film
    import frbfast.runup as ru
    from frbfast.store import StoreError

    with pytest.raises(StoreError, match=r"load\(123\): expected the path"):
        ru.load(123)
    _api(
        lambda: film.evaluate(
            clearance=15e-6, length=4e-3, radius=3e-3, viscosity=12e-3, dx=1e-6, dy=0.0, method="table", table="x"
        ),
        "table = 'x': expected a FilmTable",
    )
    import numpy as np

    with pytest.raises(params.ParameterError) as exc:
        params.check_real("x", np.float64(-1.0), lo=0.0)
    assert "np.float64" not in str(exc.value) and "x = -1.0" in str(exc.value)


def test_rtol_above_the_converged_range_warns():
    import frbfast.runup as ru

    with pytest.warns(params.AccuracyWarning, match="rtol = 0.05: above 0.01"):
        ru.runup(load_case("point_mass", {"rtol": 0.05}), t_end=0.002, dt=5e-4, progress=False)


# --------------------------------------------- fuzzed: every command exits 0 or says what was wrong

CASE_KEYS = [
    "C_inner",
    "C_outer",
    "L_inner",
    "mu_outer",
    "m_ring",
    "I_ring",
    "unbalance_kgm",
    "gravity",
    "edge_pressure",
    "cavitation_margin",
    "wedge",
    "shear",
    "drag",
    "film",
    "film_model",
    "torque",
    "shaft_speed_rpm",
    "run_up_rpm_per_s",
    "rtol",
    "atol",
    "output_dt",
    "oil",
    "nosuch",
    "base",
]
VALUE_TEXT = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-10, 10**7).map(str),
    st.sampled_from(
        [
            "true",
            "false",
            '"mean"',
            '"thesis"',
            '"finite"',
            '"5W-30"',
            '"table"',
            "[1000, 2000]",
            "[0, 1e9]",
            "[]",
            '"x"',
            "",
            "nan",
            "{a = 1}",
            "[[0, 1], [1, 2]]",
        ]
    ),
    st.text(alphabet='abc01.-e[]"=, ', max_size=8),
)


@settings(max_examples=30, deadline=None, derandomize=True)
@given(
    sets=st.lists(st.tuples(st.sampled_from(CASE_KEYS), VALUE_TEXT), max_size=3),
    extra=st.lists(
        st.sampled_from(
            [
                ["--dt", "-1"],
                ["--dt", "abc"],
                ["--t-end", "0"],
                ["--film", "exact"],
                ["--newton", "full"],
                ["--snapshot-rpm", "5e3"],
                ["--resume"],
            ]
        ),
        max_size=2,
    ),
)
def test_fuzzed_runup_arguments_exit_plainly(sets, extra, tmp_path_factory):
    """Random case keys and values and CLI options on a short run-up: exit 0, or exit 1 or 2 with one
    line "frbfast: ..." that says what was wrong; never a traceback."""
    import contextlib
    import io

    out = tmp_path_factory.mktemp("fuzz")
    argv = ["runup", "point_mass", "--t-end", "0.002", "--dt", "5e-4", "--no-plots", "--quiet", "--out", str(out)]
    for k, v in sets:
        argv += ["--set", f"{k}={v}"]
    for e in extra:
        argv += e
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            rc = main(argv)
        except SystemExit as exc:  # argparse's own refusal (an unknown option value): exit 2, one usage
            rc = exc.code
    text = err.getvalue()
    assert rc in (0, 1, 2) and "Traceback" not in text, (argv, text)
    if rc:
        assert "error" in text.strip().splitlines()[-1], (argv, text)
