"""``frbfast equilibrium``: the steady operating point, and the thermal state's sweep."""

from __future__ import annotations

import json

import numpy as np

from .. import params
from . import common


def register(sub):
    """Add the command's parser to the subparsers ``sub``."""
    p = sub.add_parser("equilibrium", help="steady operating point at constant shaft speed")
    p.add_argument("case", help="bundled case name or TOML file (path.toml[:section])")
    p.add_argument("--rpm", type=float, required=True, help="shaft speed (RPM); with --rpm-max the sweep's first")
    common.add_json(p)
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a case value")
    g = p.add_argument_group("thermal (a case with an oil: --set oil=5W-30 --set oil_supply_temperature_c=90)")
    g.add_argument("--rpm-max", type=float, help="sweep from --rpm to this speed (RPM)")
    g.add_argument("--points", type=int, default=12, help="speeds in the sweep, default 12")
    g.add_argument("--out", help="directory for the sweep's thermal.json and thermal.png")
    p.set_defaults(func=run)


def run(args):
    from .. import equilibrium
    from ..cases import load_case

    case = load_case(args.case, args.set)
    if isinstance(case, params.PointMassCase) and case.frb.thermal is not None:
        return _thermal(args, case, case.frb.thermal)
    if args.rpm_max is not None or args.out:
        raise params.ParameterError(
            "--rpm-max, --out: a sweep is of the thermal state; give the case an oil "
            "(--set oil=5W-30 --set oil_supply_temperature_c=90)"
        )
    eq = equilibrium.solve(case, args.rpm)
    if args.json:
        print(json.dumps(eq.as_dict(), indent=2))
        return 0
    d = eq.as_dict()
    print(
        f"steady operating point of {case.name!r} at {args.rpm:g} RPM "
        f"(wedge {d['formulation']['wedge']}, cavitation margin {d['formulation']['cavitation_margin_pa']:g} Pa)"
    )
    rows = [
        ("eps_inner (shaft in ring)", f"{eq.eps_inner:.6f}"),
        ("eps_outer (ring in housing)", f"{eq.eps_outer:.6f}"),
        ("attitude inner / outer", f"{eq.attitude_inner_deg:.2f} / {eq.attitude_outer_deg:.2f} deg"),
        ("ring speed", f"{eq.ring_speed_rpm:.1f} RPM"),
        ("ring speed ratio", f"{eq.ring_speed_ratio:.5f}"),
        ("pressure force inner / outer", f"{eq.force_inner_n:.5g} / {eq.force_outer_n:.5g} N"),
        ("film load (pressure + drag)", f"{eq.load_inner_n:.5g} / {eq.load_outer_n:.5g} N"),
        ("peak pressure inner / outer", f"{eq.peak_pressure_inner_pa:.4g} / {eq.peak_pressure_outer_pa:.4g} Pa"),
        ("friction torque on shaft", f"{eq.torque_shaft_nm:.4g} N m"),
        (
            "power loss inner / outer / total",
            f"{eq.power_loss_inner_w:.4g} / {eq.power_loss_outer_w:.4g} / {eq.power_loss_w:.4g} W",
        ),
    ]
    for k, v in rows:
        print(f"  {k:<34s} {v}")
    return 0


def _thermal(args, case, th):
    """`frbfast equilibrium` with the thermal state: one speed, or a sweep written to --out."""
    from pathlib import Path
    from .. import thermal

    if args.rpm_max is None:
        if args.out:
            raise params.ParameterError("--out: only a sweep (--rpm-max) writes files")
        pts = [thermal.steady_state(case, args.rpm)]
    else:
        rpm_max = params.check_real("--rpm-max", args.rpm_max, unit="RPM", lo=args.rpm)
        n = params.check_int("--points", args.points, lo=2, hi=400)
        pts = thermal.sweep(case, np.linspace(args.rpm, rpm_max, n))
    iso = thermal.isothermal_points(case, pts)
    doc = thermal.sweep_record(case, pts, iso)
    if args.out:
        out = params.make_directory("--out", args.out)
        (Path(out) / "thermal.json").write_text(json.dumps(doc, indent=2))
        from .. import plots_studies

        fig = plots_studies.thermal_sweep(pts, iso)
        fig.savefig(Path(out) / "thermal.png", dpi=110)
    if args.json:
        print(json.dumps(doc, indent=2))
        return 0
    print(
        f"steady thermal state of {case.name!r}: oil {th.oil.name} ({th.oil.source}), supply "
        f"{th.oil_supply_temperature_c:g} C at {th.oil_supply_pressure_pa:g} Pa"
    )
    print(
        f"  {'RPM':>9s} {'RSR':>8s} {'RSR iso':>8s} {'T_inner':>8s} {'T_outer':>8s} {'T_ring':>8s} "
        f"{'mu_in mPa s':>11s} {'mu_out':>7s} {'P_in W':>8s} {'P_out W':>8s} {'Q_in ml/s':>9s} {'Q_out':>7s}"
    )
    for p, e in zip(pts, iso):
        print(
            f"  {p.shaft_speed_rpm:9.0f} {p.ring_speed_ratio:8.4f} {e.ring_speed_ratio:8.4f} "
            f"{p.temperature_inner_c:8.2f} {p.temperature_outer_c:8.2f} {p.temperature_ring_c:8.2f} "
            f"{p.mu_inner_pa_s * 1e3:11.3f} {p.mu_outer_pa_s * 1e3:7.3f} {p.power_loss_inner_w:8.3f} "
            f"{p.power_loss_outer_w:8.3f} {p.flow_inner_m3_s * 1e6:9.4f} {p.flow_outer_m3_s * 1e6:7.4f}"
        )
    if args.out:
        print(f"written: {Path(out) / 'thermal.json'}, {Path(out) / 'thermal.png'}")
    return 0
