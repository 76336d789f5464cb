"""``frbfast compile``: the kernels of models compiled ahead of their first run."""

from __future__ import annotations

from .. import params


# what `frbfast compile` compiles: model -> (bundled case, overrides) of a short run-up that needs its kernels
COMPILE_MODELS = {
    "point_mass": ("point_mass", []),
    "thermal": ("point_mass", ["oil=5W-30", "oil_supply_temperature_c=90"]),
    "finite": ("point_mass", ["film_model=finite"]),
    "rotor": ("turbocharger", []),
    "thermal_rotor": ("turbocharger", ["oil=5W-30", "oil_supply_temperature_c=90"]),
}


def register(sub):
    """Add the command's parser to the subparsers ``sub``."""
    p = sub.add_parser(
        "compile",
        help="compile the kernels of models ahead of their first run (into numba's cache: "
        "NUMBA_CACHE_DIR, or __pycache__ beside the package)",
    )
    p.add_argument(
        "models",
        nargs="*",
        default=["point_mass"],
        metavar="MODEL",
        help=f"any of {', '.join(COMPILE_MODELS)}, or all (default: point_mass)",
    )
    p.add_argument("--quiet", action="store_true", help="say nothing, not even what compiles")
    p.set_defaults(func=run)


def run(args):
    """Compile (or find in numba's cache) the kernels of the given models ahead of their first run
    (:func:`frbfast.runup.compile_for` of each model's case)."""
    import time

    from .. import runup as ru
    from ..cases import load_case

    models = list(COMPILE_MODELS) if "all" in args.models else args.models
    for m in models:
        params.check_choice("model", m, tuple(COMPILE_MODELS) + ("all",))
    for m in models:
        case_name, overrides = COMPILE_MODELS[m]
        t0 = time.perf_counter()
        ru.compile_for(load_case(case_name, overrides or None))
        if not args.quiet:
            print(f"{m}: ready ({time.perf_counter() - t0:.1f} s)")
    return 0
