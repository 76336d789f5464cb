"""``frbfast runup``: a run-up into its store, its summary and its plots."""

from __future__ import annotations

import json
import sys

import numpy as np

from .. import params
from . import common


def register(sub):
    """Add the command's parser to the subparsers ``sub``."""
    p = sub.add_parser("runup", help="run-up simulation: result store, summary.json and plots")
    p.add_argument("case", help="bundled case name or TOML file (path.toml[:section])")
    p.add_argument("--film", choices=["table", "exact", "rectangle"], help="film method (default: the case's)")
    p.add_argument("--out", help="output directory: run.zarr, summary.json, *.png (default: a new temporary one)")
    p.add_argument("--dt", type=float, help="output interval (s)")
    p.add_argument("--rtol", type=float, help="relative tolerance (default: the case's rtol)")
    p.add_argument("--atol", type=float, help="absolute tolerance (m; default: the case's atol)")
    p.add_argument("--t-end", type=float, help="simulated time (s), default: the whole speed profile")
    p.add_argument(
        "--resume", action="store_true", help="continue the run stored in --out (with a later --t-end: extend a finished run)"
    )
    p.add_argument(
        "--outside-validity",
        choices=["stop", "warn"],
        default="stop",
        help="where the run leaves the film model's validity (near contact, peak pressure above "
        "200 MPa): stop with an error (default) or go on and say so in the summary",
    )
    p.add_argument(
        "--newton",
        choices=["auto", "simplified", "full"],
        default="auto",
        help="the integrator's Newton iteration (default auto: full for the point mass with table films, simplified elsewhere)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a case value")
    p.add_argument(
        "--snapshot-rpm",
        type=float,
        action="append",
        default=[],
        help="speed (RPM) of an orbit / pressure snapshot (repeatable; default 1 kHz and 90%% of top)",
    )
    p.add_argument(
        "--verify", action="store_true", help="run again at a tenth of rtol and report how far every headline number moves"
    )
    p.add_argument(
        "--accept-inaccurate-table",
        action="store_true",
        help="run even with a film table that fails its accuracy check against the exact solver",
    )
    common.add_analysis_options(p)
    common.add_json(p)
    p.set_defaults(func=run)


def run(args):
    from .. import runup as ru
    from ..cases import load_case

    case = load_case(args.case, args.set)
    common.analysis_args(args)
    _snapshot_args(args, case)
    if args.resume and args.out is None:
        raise params.ParameterError("--resume needs --out DIR (the directory of the run to continue)")
    out = common.out_dir(args.out, f"frbfast-{case.name}-")
    if args.resume and not (out / common.STORE_NAME).exists():
        raise params.ParameterError(f"--resume: no run store {str(out / common.STORE_NAME)!r} to continue")
    try:
        r = ru.runup(
            case,
            film=args.film,
            out=out / common.STORE_NAME,
            dt=args.dt,
            t_end=args.t_end,
            rtol=args.rtol,
            atol=args.atol,
            progress=not (args.quiet or args.json),
            resume=args.resume,
            newton=args.newton,
            accept_inaccurate_table=args.accept_inaccurate_table,
            verify=args.verify,
            outside_validity=args.outside_validity,
        )
    except KeyboardInterrupt:
        print(
            f"frbfast: interrupted; partial results in {out / common.STORE_NAME}; continue with --resume --out {out}",
            file=sys.stderr,
        )
        return 130
    from ..film import tables

    r.keep_films_drop_table()  # the analysis and plots need the films, not the 69 MB table
    tables.release()
    a = analyse_and_write(r, out, args)
    if args.json:
        print(json.dumps(a.summary, indent=2))
        return 0
    st = r.stats
    print(f"run-up of {case.name!r}: {r.t[-1]:.4g} s simulated, {r.shaft_speed_rpm[-1]:,.0f} RPM reached, store {r.store}")
    print(
        f"  integrator: {st['accepted']:,} steps accepted, {st['rejected']:,} rejected; {st['jacobians']:,} "
        f"Jacobian evaluations, {st['rhs_evaluations']:,} separate right-hand-side evaluations, "
        f"{st['rhs_jumps']:,} steps across a shear jump; wall {r.meta.get('wall_time_s', float('nan')):.2f} s"
    )
    from ..analysis import summary_text

    print(summary_text.format_summary(a.summary))
    print(f"  wrote {out / 'summary.json'}{'' if args.no_plots else ' and the plots'} in {out}")
    return 0


def _snapshot_args(args, case):
    """--snapshot-rpm speeds must lie in the speeds the run reaches (refused, never clamped)."""
    if not args.snapshot_rpm:
        return
    t_end = args.t_end if args.t_end is not None else case.run.duration  # a rotor case's: no rotor built
    prof = case.run.speed
    t = np.concatenate([[0.0], [x for x in prof.t_s if x < t_end], [t_end]])
    rpm = np.interp(t, prof.t_s, prof.w_rad_s) / params.RPM
    lo, hi = float(rpm.min()), float(rpm.max())
    for v in args.snapshot_rpm:
        params.check_real("--snapshot-rpm", v, unit="RPM", lo=max(lo, 0.0), hi=hi, lo_open=lo <= 0.0)


def analyse_and_write(r, out, args):
    from .. import report
    from ..analysis import summary

    say = not (args.quiet or args.json)  # no step of a command is silent for long
    if say:
        print("analysing the run-up (waterfalls, whirl lines, jumps) ...", file=sys.stderr, flush=True)
    a = summary.analyse(r, t_block=args.t_block, d_rpm=args.d_rpm, whirl_hz=tuple(args.whirl_hz))
    if say and not args.no_plots:
        print("writing the figures ", end="", file=sys.stderr, flush=True)
    dot = (lambda path: print(".", end="", file=sys.stderr, flush=True)) if say else None
    paths = report.write_runup(r, a, out, snapshot_rpm=args.snapshot_rpm or None, figures=not args.no_plots, on_figure=dot)
    if say and not args.no_plots:
        print(f" {len(paths) - 1} written", file=sys.stderr, flush=True)
    return a
