"""The ``frbfast`` command: a thin layer over the API (argument parsing and printing only)."""

from __future__ import annotations

import argparse
import json
import sys

from . import params as P


def _cmd_equilibrium(args):
    from . import equilibrium
    from .cases import load_case
    case = load_case(args.case, args.set)
    eq = equilibrium.solve(case, args.rpm)
    if args.json:
        print(json.dumps(eq.as_dict(), indent=2))
        return 0
    d = eq.as_dict()
    print(f"steady operating point of {case.name!r} at {args.rpm:g} RPM "
          f"(wedge {d['formulation']['wedge']}, cavitation margin {d['formulation']['cavitation_margin_pa']:g} Pa)")
    rows = [("eps_inner (shaft in ring)", f"{eq.eps_inner:.6f}"),
            ("eps_outer (ring in housing)", f"{eq.eps_outer:.6f}"),
            ("attitude inner / outer", f"{eq.attitude_inner_deg:.2f} / {eq.attitude_outer_deg:.2f} deg"),
            ("ring speed", f"{eq.ring_speed_rpm:.1f} RPM"),
            ("ring speed ratio", f"{eq.ring_speed_ratio:.5f}"),
            ("film force inner / outer", f"{eq.force_inner_n:.5g} / {eq.force_outer_n:.5g} N"),
            ("peak pressure inner / outer", f"{eq.peak_pressure_inner_pa:.4g} / {eq.peak_pressure_outer_pa:.4g} Pa"),
            ("friction torque on shaft", f"{eq.torque_shaft_nm:.4g} N m"),
            ("power loss inner / outer / total", f"{eq.power_loss_inner_w:.4g} / {eq.power_loss_outer_w:.4g} / "
                                                 f"{eq.power_loss_w:.4g} W")]
    for k, v in rows:
        print(f"  {k:<34s} {v}")
    return 0


def _cmd_cases(args):
    from .cases import bundled_names, load_case
    for name in bundled_names():
        c = load_case(name)
        print(f"{name:<14s} {type(c).__name__}")
    return 0


def build_parser():
    ap = argparse.ArgumentParser(prog="frbfast", description="Floating ring bearing run-up simulation")
    sub = ap.add_subparsers(dest="command", required=True)

    p = sub.add_parser("equilibrium", help="steady operating point at constant shaft speed")
    p.add_argument("case", help="bundled case name or TOML file (path.toml[:section])")
    p.add_argument("--rpm", type=float, required=True, help="shaft speed (RPM)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a case value")
    p.set_defaults(func=_cmd_equilibrium)

    p = sub.add_parser("cases", help="list the bundled cases")
    p.set_defaults(func=_cmd_cases)
    return ap


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except P.ParameterError as exc:
        print(f"frbfast: error: {exc}", file=sys.stderr)
        return 2
    except RuntimeError as exc:
        print(f"frbfast: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
