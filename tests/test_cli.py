"""The command line: each command runs, prints what it says, and refuses bad input clearly."""

import json
import numpy as np

from frbfast.cli import main


def test_equilibrium_json(capsys):
    assert main(["equilibrium", "verification", "--rpm", "120", "--json", "--set", 'film="exact"']) == 0
    d = json.loads(capsys.readouterr().out)
    for key in (
        "eps_inner",
        "eps_outer",
        "attitude_inner_deg",
        "ring_speed_ratio",
        "force_inner_n",
        "peak_pressure_outer_pa",
        "power_loss_w",
        "formulation",
    ):
        assert key in d
    assert abs(d["load_inner_n"] - 0.2 * 9.81) < 1e-6 * 0.2 * 9.81  # pressure + drag carry the weight
    assert d["force_inner_n"] > 0 and d["load_outer_n"] > 0  # pressure force; pressure + drag


def test_equilibrium_bad_key(capsys):
    assert main(["equilibrium", "point_mass", "--rpm", "1000", "--set", "C_iner=1e-5"]) == 2
    assert "did you mean 'C_inner'" in capsys.readouterr().err


EXPECTED_PLOTS = [
    "waterfall_shaft",
    "waterfall_ring",
    "waterfall_relative",
    "waterfall3d_shaft",
    "waterfall3d_ring",
    "waterfall3d_relative",
    "orders_shaft",
    "orders_ring",
    "eccentricity",
    "ring_speed_ratio",
    "velocities",
    "peak_pressure",
    "film_force",
    "orbits",
    "pressure_profiles",
]


def test_runup_command_writes_store_summary_and_plots(tmp_path, capsys):
    import matplotlib.image as mpimg

    out_dir = tmp_path / "r"
    assert (
        main(
            [
                "runup",
                "point_mass",
                "--t-end",
                "1.0",
                "--out",
                str(out_dir),
                "--quiet",
                "--whirl-hz",
                "300",
                "--snapshot-rpm",
                "10000",
                "--snapshot-rpm",
                "20000",
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "25,000 RPM reached" in out and "ring speed ratio" in out and "jump speeds" in out
    assert (out_dir / "run.zarr" / "zarr.json").exists()
    s = json.loads((out_dir / "summary.json").read_text())
    for key in (
        "case",
        "film",
        "rpm_range",
        "waterfall",
        "lines",
        "jumps",
        "jump_speeds_rpm",
        "whirl_ratios",
        "ring_speed_ratio",
        "maxima",
        "stats",
    ):
        assert key in s
    assert s["whirl_ratios"][0]["shaft_hz"] == 300.0 and 24000.0 <= s["rpm_range"][1] <= 25000.0
    assert 0.0 < s["ring_speed_ratio"]["min"] <= s["ring_speed_ratio"]["max"] < 0.5
    assert any(ln["kind"] == "subsynchronous" and ln["body"] for ln in s["lines"])
    for name in EXPECTED_PLOTS:
        img = mpimg.imread(out_dir / f"{name}.png")
        assert img.shape[0] >= 380 and img.shape[1] >= 780, (name, img.shape)  # 8 x 5 in (or wider) at 100 dpi
        assert img[..., :3].std() > 0.02, name  # not a blank canvas


def test_runup_bad_analysis_option(tmp_path, capsys):
    assert main(["runup", "point_mass", "--t-end", "0.01", "--out", str(tmp_path), "--t-block", "-1"]) == 2
    assert "--t-block = -1" in capsys.readouterr().err


def test_build_tables_check(capsys):
    assert main(["build-tables", "--check", "--samples", "300"]) == 0
    out = capsys.readouterr().out
    assert "eps<=0.99 lambda>0" in out and "0.99<eps<=top" in out and "verdict: PASS" in out
    assert main(["build-tables", "--check", "--samples", "300", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["pass"] is True and d["worst"] <= d["tolerance"]


def test_finite_table_check_defaults_to_a_thousand_states_and_prints_each_percentiles_interval(capsys, monkeypatch):
    """--check of the finite table solves each state on Dask: its default sample is a thousand states (the
    short table's hundred thousand would take hours), and each percentile comes with its 95 % interval."""
    from frbfast.builders import finite_check
    from frbfast.cli import tables

    seen = {}

    def check(path, n, seed, **kw):  # the solves stand-in: errors 1 .. n / 1e6, a known order
        seen["n"] = n
        e = np.arange(1, n + 1) * 1e-6
        return {"force": e, "J": e, "drag": e, "drag_of_J": e, "peak": e}

    monkeypatch.setattr(finite_check, "check", check)
    assert main(["build-tables", "--film-model", "finite", "--check"]) == 0
    out = capsys.readouterr().out
    assert seen["n"] == tables.FINITE_SAMPLES == 1000
    # the 99th percentile of 1 .. 1000 (x 1e-6) is 990.01e-6; its interval the 983rd to the 997th
    assert "99th percentile 9.90e-04 [9.8e-04, 1.0e-03]" in out and "99.9th percentile 9.99e-04 [1.0e-03, -]" in out
    assert "  drag/J median" in out and "drag/J: the drag's relative to J" in out
    assert main(["build-tables", "--film-model", "finite", "--check", "--samples", "20000", "--json"]) == 0
    assert seen["n"] == 20000 and json.loads(capsys.readouterr().out)["relative_errors"]["force"]["p99_interval"][1] is not None


def test_cases_listing(capsys):
    assert main(["cases"]) == 0
    out = capsys.readouterr().out
    assert "point_mass" in out and "sensitivity" in out and "thesis 4.2" in out
    assert main(["cases", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["demonstrator"]["kind"] == "BeamCaseSpec" and "finite-element" in d["demonstrator"]["description"]


def test_version(capsys):
    import pytest

    import frbfast

    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0 and capsys.readouterr().out.strip() == f"frbfast {frbfast.__version__}"


def test_short_runs_succeed_and_say_what_was_not_analysed(tmp_path, capsys):
    """A run that integrates fine but is shorter than one FFT block exits 0 with a summary."""
    for t_end in ("0.05", "0.2"):
        out = tmp_path / t_end
        assert main(["runup", "point_mass", "--t-end", t_end, "--out", str(out), "--quiet", "--no-plots"]) == 0
        s = json.loads((out / "summary.json").read_text())
        assert s["status"] == "complete" and s["waterfall"] is None and s["lines"] == []
        assert "waterfalls" in s["not_analysed"][0]["analysis"] and s["not_analysed"][0]["why"]
        assert s["maxima"]["eps_s_star"]["value"] > 0 and s["ring_speed_ratio"]["max"] > 0
        assert "not analysed" in capsys.readouterr().out


def test_constant_speed_run_gets_a_summary(tmp_path, capsys):
    out = tmp_path / "v"
    assert main(["runup", "verification", "--t-end", "0.5", "--out", str(out), "--quiet", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)  # --json: the summary on standard output
    assert s == json.loads((out / "summary.json").read_text())
    assert s["waterfall"] is None and s["not_analysed"] and s["rpm_range"] == [120.0, 120.0]


def test_verify_reports_how_far_the_headline_numbers_move(tmp_path, capsys):
    out = tmp_path / "r"
    assert (
        main(
            ["runup", "point_mass", "--t-end", "0.8", "--out", str(out), "--quiet", "--no-plots", "--whirl-hz", "250", "--verify"]
        )
        == 0
    )
    text = capsys.readouterr().out
    v = json.loads((out / "summary.json").read_text())["verification"]
    assert v["rtol"] == 1e-3 and v["rtol_tight"] == 1e-4 and (out / "run_verify.zarr").exists()
    m = v["maxima"]["eps_s_star"]
    assert m["tight"] > 0 and m["moved_relative"] == abs(m["value"] - m["tight"]) / m["tight"]
    assert v["ring_speed_ratio"]["max"]["moved"] < 0.01 and "verification: the same run at rtol 1.0e-04" in text


def test_a_reader_that_leaves_early_gets_no_traceback(monkeypatch, capsys):
    """`frbfast ... | head -1`: the pipe closes under the command (here: its read end closed before the
    command writes); it ends quietly with exit 141 (as a shell reports SIGPIPE), no traceback."""
    import os
    import sys
    from frbfast.cli import main

    r, w = os.pipe()
    os.close(r)
    out = os.fdopen(w, "w", buffering=1)
    monkeypatch.setattr(sys, "stdout", out)
    try:
        rc = main(["cases"])
    finally:
        monkeypatch.undo()
        try:
            out.close()
        except OSError:
            pass
    assert rc == 141
    assert "Traceback" not in capsys.readouterr().err
