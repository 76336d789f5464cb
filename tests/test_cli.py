"""The command line: each command runs, prints what it says, and refuses bad input clearly."""

import json

from frbfast.cli import main


def test_equilibrium_json(capsys):
    assert main(["equilibrium", "verification", "--rpm", "120", "--json", "--set", "film=\"exact\""]) == 0
    d = json.loads(capsys.readouterr().out)
    for key in ("eps_inner", "eps_outer", "attitude_inner_deg", "ring_speed_ratio", "force_inner_n",
                "peak_pressure_outer_pa", "power_loss_w", "formulation"):
        assert key in d
    assert abs(d["force_inner_n"] - 0.2 * 9.81) < 1e-6 * 0.2 * 9.81


def test_equilibrium_bad_key(capsys):
    assert main(["equilibrium", "point_mass", "--rpm", "1000", "--set", "C_iner=1e-5"]) == 2
    assert "did you mean 'C_inner'" in capsys.readouterr().err


def test_runup_command(tmp_path, capsys):
    assert main(["runup", "point_mass", "--t-end", "0.05", "--out", str(tmp_path / "r"), "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "1,250 RPM reached" in out and "ring speed ratio" in out and (tmp_path / "r" / "zarr.json").exists()


def test_build_tables_check(capsys):
    assert main(["build-tables", "--check", "--samples", "300"]) == 0
    out = capsys.readouterr().out
    assert "eps<=0.99 lambda>0" in out and "0.99<eps<=top" in out


def test_cases_listing(capsys):
    assert main(["cases"]) == 0
    out = capsys.readouterr().out
    assert "point_mass" in out and "sensitivity" in out
