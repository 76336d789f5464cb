"""``frbfast campbell``: natural frequencies of a rotor on its linearised bearings against speed."""

from __future__ import annotations

import json

import numpy as np

from .. import params
from . import common


def register(sub):
    """Add the command's parser to the subparsers ``sub``."""
    p = sub.add_parser("campbell", help="natural frequencies of a rotor on its linearised FRB against speed")
    p.add_argument("case", help="rotor case (demonstrator, turbocharger, or a rotor TOML file)")
    p.add_argument("--rpm-max", type=float, default=None, help="top speed (RPM), default the case's top speed")
    p.add_argument("--points", type=int, default=20, help="number of speeds")
    p.add_argument(
        "--f-max-hz",
        type=float,
        default=None,
        help="highest natural frequency kept (Hz), default 1.25 x the top speed's frequency",
    )
    p.add_argument("--n-modes", type=int, default=None, help="Craig-Bampton modes of the shaft (0: full model)")
    p.add_argument("--out", help="output directory: campbell.json, campbell.png, mode_shapes.png (default: a new temporary one)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a case value")
    common.add_json(p)
    p.set_defaults(func=run)


def _rotor_case(spec, name, n_modes):
    """The rotor case of a finite-element (demonstrator) or rotor (turbocharger) case spec."""
    from ..models import registry

    if isinstance(spec, params.PointMassCase):
        raise params.ParameterError(f"case {name!r}: the Campbell diagram needs a rotor case (demonstrator, turbocharger)")
    return registry.built_case(spec, n_modes=n_modes)


def run(args):
    from .. import linear
    from ..cases import load_case

    spec = load_case(args.case, args.set)
    n_modes = None if args.n_modes is None else params.check_int("--n-modes", args.n_modes, lo=0)
    n = params.check_int("--points", args.points, lo=2)
    case = _rotor_case(spec, args.case, n_modes)
    rpm_max = args.rpm_max if args.rpm_max is not None else float(np.max(case.run.speed.w_rad_s)) / params.RPM
    params.positive("--rpm-max", rpm_max, "RPM")
    f_max = None if args.f_max_hz is None else params.positive("--f-max-hz", args.f_max_hz, "Hz")
    out = common.out_dir(args.out, f"frbfast-campbell-{case.name}-")
    rpms = np.linspace(0.0, rpm_max, n)  # 0 RPM: the films as squeeze-film dampers about the centre
    cb = linear.campbell(case, rpms, f_max_hz=f_max)
    lin, _ = linear.linearised(case, rpms[-1])
    f, z, d, v = lin.modes(rpms[-1] * params.RPM)
    keep = (f <= cb["f_max_hz"]) & (z < linear.OVERDAMPED_ZETA)
    shapes = linear.physical_shapes(case, v[:, keep])
    from .. import report

    report.write_campbell(cb, case.rotor.physical_dof(), case.rotor.z, f[keep], [x for x, k in zip(d, keep) if k], shapes, out)
    data = linear.campbell_record(case, cb, linear.bearing_coefficients(case, rpms))
    text = json.dumps(data, indent=2, allow_nan=False)
    (out / "campbell.json").write_text(text)
    if args.json:
        print(text)
        return 0
    print(
        f"Campbell diagram of {case.name!r} ({case.rotor.description}), {n} speeds to {rpm_max:,.0f} RPM, "
        f"modes up to {cb['f_max_hz']:,.0f} Hz, {len(cb['branches'])} branches"
    )
    last = [
        (b["freq_hz"][-1], b["zeta"][-1], b["direction"][-1], b["overdamped"][-1])
        for b in cb["branches"]
        if np.isfinite(b["freq_hz"][-1])
    ]
    print(
        f"  at {rpms[-1]:,.0f} RPM: "
        + ", ".join(f"{a:.1f} Hz {c} (zeta {zz:+.3f}{', overdamped' if o else ''})" for a, zz, c, o in sorted(last))
    )
    print(
        f"  wrote {out / 'campbell.png'}, {out / 'mode_shapes.png'}, {out / 'campbell.json'} (with the FRBs' "
        "stiffness and damping coefficients per film)"
    )
    return 0
