"""``frbfast compare``: two run-ups side by side (two bearing designs, or one design two ways)."""

from __future__ import annotations

import sys

from .. import params
from . import common


def register(sub):
    """Add the command's parser to the subparsers ``sub``."""
    p = sub.add_parser(
        "compare",
        help="run two cases (e.g. turbocharger and turbocharger_sfrb) and draw their "
        "waterfalls, whirl lines and eccentricities side by side",
    )
    p.add_argument("case_a", help="bundled case name or TOML file (path.toml[:section])")
    p.add_argument("case_b", help="the case to compare it with")
    p.add_argument("--set-a", action="append", default=[], metavar="KEY=VALUE", help="override a value of case A")
    p.add_argument("--set-b", action="append", default=[], metavar="KEY=VALUE", help="override a value of case B")
    p.add_argument("--film", choices=["table", "exact", "rectangle"], help="film method of both (default: each case's)")
    p.add_argument("--t-end", type=float, help="simulated time of both (s), default: each case's whole profile")
    p.add_argument(
        "--out",
        help="output directory: a/ and b/ (each run's store and summary.json), compare.json, "
        "compare.png (default: a new temporary one)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    common.add_analysis_options(p)
    common.add_json(p)
    p.set_defaults(func=run)


def run(args):
    from .. import report
    from .. import runup as ru
    from ..analysis import summary, summary_text
    from ..cases import load_case

    common.analysis_args(args)
    cases = [load_case(args.case_a, args.set_a), load_case(args.case_b, args.set_b)]  # both checked first
    if args.t_end is not None:
        params.positive("--t-end", args.t_end, "s")
    same = cases[0].name == cases[1].name
    labels = [f"{t}: {c.name}" for t, c in zip("AB", cases)] if same else [c.name for c in cases]
    out = common.out_dir(args.out, f"frbfast-compare-{cases[0].name}-{cases[1].name}-")
    say = not (args.quiet or args.json)
    runs = []
    for tag, label, case in zip(("a", "b"), labels, cases):
        d = params.make_directory("--out", out / tag)
        try:
            r = ru.runup(case, film=args.film, out=d / common.STORE_NAME, t_end=args.t_end, progress=say)
        except KeyboardInterrupt:
            print(f"frbfast: interrupted; partial results in {d / common.STORE_NAME}", file=sys.stderr)
            return 130
        r.keep_films_drop_table()
        if say:
            print(f"analysing {label} ...", file=sys.stderr, flush=True)
        a = summary.analyse(r, t_block=args.t_block, d_rpm=args.d_rpm, whirl_hz=tuple(args.whirl_hz))
        summary.write_summary(a, d / "summary.json")
        runs.append((label, r, a))
    paths = report.write_comparison(runs, out, figures=not args.no_plots)
    if args.json:
        print((out / "compare.json").read_text())
        return 0
    for label, _, a in runs:
        print(summary_text.format_summary(a.summary).replace(f"run-up of {a.summary['case']!r}", f"{label}:", 1))
    print(f"  wrote {', '.join(paths)}")
    return 0
