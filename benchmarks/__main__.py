"""Benchmark runner: ``python -m benchmarks [--quick] [--out DIR] [--report] [SECTION ...]``.

Runs the sections in one process and writes RESULTS.md and results.json (machine, versions,
date, command, figures) into ``--out`` (default: this directory).
"""

import argparse
import datetime
import json
import os
import platform
import sys
import time

from . import (
    coldstart_bench,
    film_eval,
    finite_bench,
    memory_bench,
    runup_bench,
    sfrb_bench,
    shear_bench,
    sweep_bench,
    thermal_bench,
    turbo_bench,
)

SECTIONS = {
    "film": film_eval,
    "runup": runup_bench,
    "finite": finite_bench,
    "shear": shear_bench,
    "turbocharger": turbo_bench,
    "sfrb": sfrb_bench,
    "thermal": thermal_bench,
    "memory": memory_bench,
    "sweep": sweep_bench,
    "coldstart": coldstart_bench,
}


def environment(argv):
    """The machine, the versions, the date and the command (``argv``: the runner's arguments)."""
    import numba
    import numpy
    import scipy
    import frbfast  # noqa: F401

    cpu = ""
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return {
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "command": "python -m benchmarks " + " ".join(argv),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, {cpu}",
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "numba": numba.__version__,
    }


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m benchmarks")
    ap.add_argument("sections", nargs="*", default=list(SECTIONS), help=f"any of {', '.join(SECTIONS)}")
    ap.add_argument("--quick", action="store_true", help="small sizes (well under a minute)")
    ap.add_argument(
        "--out",
        default=None,
        help="where RESULTS.md and results.json go (default: this directory; with --quick a "
        "temporary one, so that a quick run never overwrites the full results)",
    )
    ap.add_argument("--report", action="store_true", help="only rewrite RESULTS.md from results.json")
    argv = sys.argv[1:] if argv is None else list(argv)
    args = ap.parse_args(argv)
    if args.out is None:
        import tempfile

        here = os.path.dirname(os.path.abspath(__file__))
        args.out = os.path.join(tempfile.gettempdir(), "frbfast-benchmarks-quick") if args.quick else here
        if args.quick:
            print(f"[benchmarks] --quick: results go to {args.out} (the full results stay as they are)", file=sys.stderr)
    if args.report:
        args.sections = []
    for s in args.sections:
        if s not in SECTIONS:
            ap.error(f"unknown section {s!r}; allowed: {', '.join(SECTIONS)}")
    env = environment(argv)
    # a run of some sections keeps the others' figures from the last run (each section says when)
    path = os.path.join(args.out, "results.json")
    results = {}
    if os.path.exists(path) and (args.report or set(args.sections) != set(SECTIONS)):
        with open(path) as f:
            results = json.load(f)
        if results.get("quick") != args.quick:
            results = {}
    if args.report:
        env = results.get("environment", env)
    results.update({"environment": env, "quick": args.quick})
    for name in args.sections:
        t0 = time.perf_counter()
        res = SECTIONS[name].run(quick=args.quick)
        print(f"[benchmarks] {name}: {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
        res["_when"] = {"date": env["date"], "command": env["command"]}
        results[name] = res
    parts = []
    for name, mod in SECTIONS.items():
        if name in results:
            w = results[name].get("_when", {})
            parts.append(mod.markdown(results[name]))
            parts.append(f"\n_(section measured {w.get('date', '?')} by `{w.get('command', '?')}`)_\n")
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(results, f, indent=2)
    head = [
        "# Benchmark results",
        "",
        f"- latest command: `{env['command']}` ({env['date']}); each section says when it was measured",
        f"- machine: {env['machine']}",
        f"- python {env['python']}, numpy {env['numpy']}, scipy {env['scipy']}, numba {env['numba']}",
        "- timings are medians of repetitions in one process; these machines are shared and noisy, "
        "so compare ratios within one run",
        "- how these figures came about, and what was tried and dropped: benchmarks/HISTORY.md",
        "",
    ]
    tail = []
    with open(os.path.join(args.out, "RESULTS.md"), "w") as f:
        f.write("\n".join(head + parts + tail) + "\n")
    print("\n".join(head + parts))
    return 0


if __name__ == "__main__":
    sys.exit(main())
