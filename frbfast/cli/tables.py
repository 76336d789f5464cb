"""``frbfast build-tables``: build or check the film tables."""

from __future__ import annotations

import json

from .. import params
from . import common


SHORT_SAMPLES = 100_000  # --check's default random states: the short table's (exact solver: seconds)
FINITE_SAMPLES = 1_000  # and the finite table's (finite-film solves on Dask)


def register(sub):
    """Add the command's parser to the subparsers ``sub``."""
    p = sub.add_parser("build-tables", help="build (or --check) the film look-up tables")
    p.add_argument(
        "--film-model",
        choices=["short", "finite"],
        default="short",
        help="the film model whose table to build (the case key film_model): the short-film table "
        "(default) or the finite-length film table (on Dask, resumable)",
    )
    p.add_argument(
        "--length-ratio",
        type=float,
        default=None,
        help="--film-model finite: a table around this L/D (0.9x .. 1.1x) instead of the default range",
    )
    p.add_argument(
        "--scheduler",
        help="--film-model finite: address of a running Dask scheduler (tcp://host:port); "
        "default: a local cluster of --workers processes",
    )
    p.add_argument(
        "--out",
        help="directory of the store (default: the package's shipped tables; --film-model finite: "
        "the user cache directory, $FRBFAST_CACHE or ~/.cache/frbfast)",
    )
    p.add_argument(
        "--grid",
        help="grid, e.g. n_theta=96,n_a=128,n_t=112,eps_top=0.998,u_min=1e-14,"
        "kappa=5,theta0=0.2,flag_tol=8e-6 (any subset); --film-model finite: "
        "ld_min=0.4,ld_max=1.2,n_ld=5,n_theta=16,n_a=33,n_v=21,v_map=asinh,v_end0=0.001,"
        "v_end1=0.015,eps_top=0.99,n_psi=256,n_zeta=32",
    )
    p.add_argument(
        "--reuse",
        metavar="TABLE",
        help="--film-model finite: a finite table store whose rows at this grid's very nodes are copied, not "
        "solved again (a grid that halves its L/D or theta spacing over its range shares every second row)",
    )
    p.add_argument("--check", action="store_true", help="verify the tables against the exact solver")
    p.add_argument(
        "--samples",
        type=int,
        default=None,
        help=f"random states for --check (default {SHORT_SAMPLES:,} for the short-film table, {FINITE_SAMPLES:,} for the "
        "finite one, whose every state is a finite-film solve: about a minute per thousand on 2 cores)",
    )
    p.add_argument("--seed", type=int, default=0, help="random seed for --check")
    common.add_json(p)
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: 2)")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.set_defaults(func=run)


def run(args):
    from ..builders import film_tables
    from ..film import tables

    if args.film_model == "finite":
        return _finite(args)
    if args.length_ratio is not None or args.scheduler or args.reuse:
        raise params.ParameterError(
            "--length-ratio, --scheduler and --reuse are options of --film-model finite (the short-film "
            "table has no L/D and builds in worker processes)"
        )
    if args.check:
        n = params.check_int("--samples", SHORT_SAMPLES if args.samples is None else args.samples, lo=1)
        path = None if args.out is None else f"{args.out}/{film_tables.DEFAULT_NAME}"
        t = tables.load(path, accept_inaccurate=True)
        report = tables.check(t, n=n, seed=args.seed)
        ok, worst = tables.verdict(report)
        if args.json:
            print(
                json.dumps(
                    {
                        "table": t.path,
                        "samples": n,
                        "report": report,
                        "pass": ok,
                        "tolerance": tables.ACCURACY_TOL,
                        "worst": worst,
                    },
                    indent=2,
                )
            )
        else:
            print(f"checking {t.path} against the exact solver ({n} random states per band)")
            print(tables.format_report(report))
            print(
                f"verdict: {'PASS' if ok else 'FAIL'}: largest relative error {worst:.2e} (tolerance {tables.ACCURACY_TOL:.0e})"
            )
        return 0 if ok else 1
    try:
        grid = film_tables.Grid.parse(args.grid) if args.grid else film_tables.Grid()
    except ValueError as exc:
        raise params.ParameterError(str(exc)) from None
    if args.workers is not None:
        params.check_int("--workers", args.workers, lo=1)
    out = str(common.out_dir(args.out, None)) if args.out else str(tables.default_path().parent)
    path = film_tables.build(out, grid, workers=args.workers, progress=not args.quiet)
    print(f"wrote {path}")
    return 0


def _finite(args):
    from ..builders import finite_check as checker
    from ..builders import finite_tables as builder
    from ..film import finite_format, finite_tables

    try:
        grid = finite_format.FiniteGrid.parse(args.grid) if args.grid else finite_format.FiniteGrid()
    except ValueError as exc:
        raise params.ParameterError(str(exc)) from None
    if args.length_ratio is not None:
        ld = params.check_real("--length-ratio", args.length_ratio, lo=0.06, hi=3.5)
        if not args.grid:  # a narrow table around that L/D (four nodes: the cubic's least)
            from dataclasses import replace

            grid = replace(grid, ld_min=round(0.9 * ld, 4), ld_max=round(1.1 * ld, 4), n_ld=4)
    if args.scheduler:
        from ..cluster import check_scheduler_address

        check_scheduler_address(args.scheduler)
    workers = params.check_int("--workers", args.workers, lo=1) if args.workers is not None else 2
    if args.check:
        n = params.check_int("--samples", FINITE_SAMPLES if args.samples is None else args.samples, lo=1)
        path = f"{args.out}/{finite_format.DEFAULT_NAME}" if args.out else str(finite_tables.shipped_path())
        rep = checker.check(path, n=n, seed=args.seed, scheduler=args.scheduler, n_workers=workers, progress=not args.quiet)
        summary = {k: checker.percentiles(rep[k]) for k in ("force", "J", "drag", "drag_of_J", "peak")}
        if args.json:
            print(json.dumps({"table": path, "samples": n, "relative_errors": summary}, indent=2))
        else:
            print(
                f"checking {path} against the finite solver ({n} random states, relative errors; drag/J: the drag's "
                "relative to J; in brackets each percentile's 95 % interval)"
            )
            for k, v in summary.items():
                p99, p999 = checker.with_interval(v, "p99", 2), checker.with_interval(v, "p99.9", 2)
                print(
                    f"  {k.replace('_of_', '/'):<6s} median {v['p50']:.2e}   99th percentile {p99}   "
                    f"99.9th percentile {p999}   worst {v['max']:.2e}"
                )
        return 0
    reused = 0
    if args.reuse:
        reused = len(builder.shared_rows(grid, _finite_attrs(args.reuse)))
        if reused == 0 and not args.quiet:
            print(
                f"--reuse {args.reuse}: none of its rows lies at this grid's nodes (it needs the same builder "
                f"version, a and v nodes and solver grids as well): every row is solved",
                flush=True,
            )
    out = str(common.out_dir(args.out, None)) if args.out else str(finite_tables.user_dir())
    if not args.quiet:
        print(finite_format.build_estimate(grid, workers, reused), flush=True)
    path = builder.build(out, grid, scheduler=args.scheduler, n_workers=workers, progress=not args.quiet, reuse_from=args.reuse)
    print(f"wrote {path}")
    return 0


def _finite_attrs(path):
    """The metadata of the finite table store at ``path`` (loaded and checked: a damaged or foreign store
    is refused by name before anything is built)."""
    from ..film import finite_tables
    from ..film.tables import TableError

    try:
        return finite_tables.load(path).attrs
    except TableError as exc:
        raise params.ParameterError(f"--reuse {path!r}: {exc}") from None
