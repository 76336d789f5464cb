"""``frbfast sweep``: many run-ups on Dask, their table and response surfaces."""

from __future__ import annotations

import json

from .. import params
from . import common


def register(sub):
    """Add the command's parser to the subparsers ``sub``."""
    p = sub.add_parser("sweep", help="design sweep / sensitivity study on Dask")
    p.add_argument("spec", help="sweep spec (TOML) or the bundled study 'sensitivity'")
    p.add_argument(
        "--scheduler", help="address of a running Dask scheduler (tcp://host:port); default: a local cluster of worker processes"
    )
    p.add_argument("--workers", type=int, default=2, help="worker processes of the local cluster (default 2)")
    p.add_argument("--out", help="output directory (default: a new temporary one)")
    p.add_argument("--fit", action="append", help="fit a response surface to this output (repeatable)")
    p.add_argument("--fit-kind", choices=["gp", "poly"], default="gp", help="response surface model")
    p.add_argument("--quiet", action="store_true", help="no per-run progress lines")
    common.add_json(p)
    p.set_defaults(func=run)


def run(args):
    from .. import sweep as sw

    spec = sw.load_spec(args.spec)
    params.check_int("--workers", args.workers, lo=1)
    for o in args.fit or ():
        params.check_choice("--fit", o, sw.OUTPUTS)  # before any run, not after the sweep
    if args.scheduler is not None:
        sw.check_scheduler_address(args.scheduler)
    out = common.out_dir(args.out, f"frbfast-sweep-{spec.name}-")
    say = (lambda *a: None) if args.json else print
    from ..sweep.execute import storage_bytes

    say(
        f"sweep {spec.name!r}: {len(spec.runs)} runs of {spec.base!r} ({spec.kind}), out {out}; their stores "
        f"about {storage_bytes(spec.runs) / 2**20:,.0f} MB"
    )
    res = sw.sweep(spec, out, scheduler=args.scheduler, n_workers=args.workers, progress=not (args.quiet or args.json))
    say(sw.format_table(res))
    if "one_at_a_time" in spec.kind:
        from .. import report

        say(f"  tornado plot {report.write_tornado(res, out / 'tornado.png')}")
    fits = args.fit or ([] if spec.kind == "one_at_a_time" else list(sw.OUTPUTS))
    report = []
    for o in fits:
        try:
            rs = sw.response_surface(res.rows, spec.parameters, o, kind=args.fit_kind)
        except params.ParameterError as exc:
            say(f"  response surface of {o}: {exc}")
            continue
        report.append(rs.as_dict())
        say(f"  response surface of {o}: {rs.verdict()}")
    if report:
        (out / "response.json").write_text(json.dumps(report, indent=2))
    if args.json:
        print(json.dumps({"rows": res.rows, "response_surfaces": report, "out": str(out)}, indent=2))
        return 0
    print(f"  wrote {out / 'sweep.csv'}, {out / 'sweep.zarr'} ({res.executed} runs executed now)")
    return 0
