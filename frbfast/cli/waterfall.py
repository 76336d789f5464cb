"""``frbfast waterfall``: the analysis of a measured signal."""

from __future__ import annotations

import json

from . import common


def register(sub):
    """Add the command's parser to the subparsers ``sub``."""
    p = sub.add_parser("waterfall", help="waterfall, order analysis and whirl tracking of a measured signal (CSV)")
    p.add_argument("file", help="CSV file with a header row")
    p.add_argument("--signal", required=True, help="column of the signal (e.g. a displacement)")
    p.add_argument("--time", default="t", help="column of the time (s), default 't'")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--speed", help="column of the shaft speed (see --speed-unit)")
    g.add_argument(
        "--rpm-range", type=float, nargs=2, metavar=("A", "B"), help="shaft speed rises linearly from A to B RPM over the signal"
    )
    p.add_argument("--speed-unit", choices=["rpm", "hz", "rad/s"], default="rpm", help="unit of --speed")
    p.add_argument("--out", help="output directory: waterfall_summary.json and the plots (default: a new temporary one)")
    common.add_analysis_options(p)
    common.add_json(p)
    p.set_defaults(func=run)


def run(args):
    from ..analysis import measured

    common.analysis_args(args)
    out = common.out_dir(args.out, "frbfast-waterfall-")
    res = measured.analyse_csv(
        args.file,
        args.signal,
        time_col=args.time,
        speed_col=args.speed,
        rpm_range=args.rpm_range,
        t_block=args.t_block,
        d_rpm=args.d_rpm,
        whirl_hz=tuple(args.whirl_hz),
        speed_unit=args.speed_unit,
    )
    from .. import report

    report.write_measured(res, out, figures=not args.no_plots)
    if args.json:
        print(json.dumps(res["summary"], indent=2))
        return 0
    print(measured.format_summary(res["summary"]))
    print(f"  wrote {out / 'waterfall_summary.json'} in {out}")
    return 0
