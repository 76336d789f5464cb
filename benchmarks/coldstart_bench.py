"""Cold start: the first run of each model from an empty numba cache, its peak memory, and where the
compile time goes (per function and per signature, from numba's own compile events).

Each measurement is a fresh interpreter outside the repository with its own NUMBA_CACHE_DIR: the point
mass from an empty cache (median of 3, a new directory each), then each further model's first run in the
cache the point mass left (what a user meets when they try that model next). Then the warm full run-up
against the tree before the compile-time work (:data:`BASELINE`, from git): processes of the two trees
alternating, each timing the run-up in one process once it has compiled (what the compile-time work must
not slow down).
"""

import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from frbfast.cli import COMPILE_MODELS as MODELS  # model -> (case, overrides), as `frbfast compile` runs them

_CHILD = r"""
import collections, json, os, sys, tempfile, time
from numba.core import event
case_name, overrides = sys.argv[1], json.loads(sys.argv[2])
events, child = [], collections.defaultdict(float)
class Listener(event.Listener):
    def __init__(self):
        self.stack = []
    def on_start(self, ev):
        self.stack.append(time.perf_counter())
    def on_end(self, ev):
        el = time.perf_counter() - self.stack.pop()
        depth = len(self.stack)
        if depth:
            child[depth - 1] += el
        fn = getattr(ev.data.get("dispatcher"), "py_func", None)
        name = f"{fn.__module__}.{fn.__qualname__}" if fn is not None else "?"
        events.append((name, str(ev.data.get("args")), el - child.pop(depth, 0.0), depth))
event.register("numba:compile", Listener())
t0 = time.perf_counter()
import frbfast.runup as ru
from frbfast.cases import load_case
ru.runup(load_case(case_name, overrides or None), t_end=0.01, out=os.path.join(tempfile.mkdtemp(), "r"),
         progress=False)
wall = time.perf_counter() - t0
hwm = [l.split()[1] for l in open("/proc/self/status") if l.startswith("VmHWM")] if os.path.exists("/proc/self/status") else ["0"]
print(json.dumps({"wall_s": wall, "peak_rss_mb": int(hwm[0]) / 1024, "events": events}))
"""


def _child(case, overrides, cache):
    """One first run in a fresh interpreter; cache None: the environment's own (warm) cache."""
    env = dict(os.environ) if cache is None else dict(os.environ, NUMBA_CACHE_DIR=cache)
    r = subprocess.run(
        [sys.executable, "-c", _CHILD, case, json.dumps(overrides)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
        cwd=tempfile.gettempdir(),
    )
    return json.loads(r.stdout.strip().splitlines()[-1])


# the tree before the compile-time work (its cold start 86 s): the warm run-up must stay as fast
BASELINE = "dd22c6fd5a301f4e0fdf7a41a4ae8418d89b08e3"
AB_ROUNDS = 3

_WARM = r"""
import os, sys, tempfile, time
from frbfast.runup import runup
from frbfast.cases import load_case
d = tempfile.mkdtemp()
runup(load_case("point_mass"), t_end=0.01, out=os.path.join(d, "c"), progress=False)  # compiled or loaded
t0 = time.perf_counter()
r = runup(load_case("point_mass"), out=os.path.join(d, "r"), progress=False)
print(time.perf_counter() - t0, len(r.t_step))
"""


def _warm(tree, cache):
    """(wall s, accepted steps) of the full point-mass run-up in a fresh process of the tree ``tree``
    (its package first on the path), once compiled, with numba's cache in ``cache``."""
    env = dict(os.environ, NUMBA_CACHE_DIR=cache, PYTHONPATH=str(tree))
    r = subprocess.run(
        [sys.executable, "-c", _WARM], env=env, capture_output=True, text=True, check=True, cwd=tempfile.gettempdir()
    )
    wall, steps = r.stdout.split()[-2:]
    return float(wall), int(steps)


def warm_ab(root, cache, rounds=AB_ROUNDS):
    """The warm full run-up, the baseline tree's processes and this tree's alternating (``rounds`` each;
    this tree's with numba's cache ``cache``, the baseline's with one of its own); None where git cannot
    give the baseline (a copy outside the repository)."""
    here = Path(__file__).resolve().parents[1]
    base = Path(root) / "baseline"
    base.mkdir()
    try:
        archive = subprocess.run(["git", "-C", str(here), "archive", BASELINE], capture_output=True, check=True).stdout
        subprocess.run(["tar", "-x", "-C", str(base)], input=archive, check=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    runs = {"baseline": [], "this": []}
    caches = {"baseline": os.path.join(root, "ab-baseline"), "this": cache}
    for _ in range(rounds):
        for k, tree in (("baseline", base), ("this", here)):
            runs[k].append(_warm(tree, caches[k]))
    med = {k: statistics.median(w for w, _ in v) for k, v in runs.items()}
    return {
        "baseline": BASELINE,
        "walls_s": {k: [w for w, _ in v] for k, v in runs.items()},
        "steps": {k: v[0][1] for k, v in runs.items()},
        "median_s": med,
        "ratio": med["this"] / med["baseline"],
    }


def breakdown(events, top=15):
    """Per function: exclusive compile seconds, the number of signatures compiled and the literal ones."""
    per = {}
    for name, sig, excl, _depth in events:
        d = per.setdefault(name, {"function": name, "compile_s": 0.0, "signatures": 0, "literal_signatures": 0})
        d["compile_s"] += excl
        d["signatures"] += 1
        d["literal_signatures"] += "Literal" in sig
    rows = sorted(per.values(), key=lambda d: -d["compile_s"])
    return {
        "functions": len(rows),
        "compiles": len(events),
        "top": rows[:top],
        "total_compile_s": sum(d["compile_s"] for d in rows),
        "repeated": [d for d in rows if d["signatures"] > 1 and d["compile_s"] > 0.5],
    }


def run(quick=False):
    repeats = 1 if quick else 3
    models = {"point_mass": MODELS["point_mass"]} if quick else MODELS
    pm = []
    with tempfile.TemporaryDirectory() as root:
        for i in range(repeats):  # --quick checks the harness only: the warm cache, no compiling
            cache = None if quick else os.path.join(root, f"cache{i}")
            pm.append(_child(*MODELS["point_mass"], cache))
        further = {}
        for label, (case, over) in models.items():
            if label != "point_mass":
                further[label] = _child(case, over, os.path.join(root, "cache0"))
        ab = None if quick else warm_ab(root, os.path.join(root, "cache0"))
    walls = [r["wall_s"] for r in pm]
    med = sorted(range(len(pm)), key=lambda i: walls[i])[len(pm) // 2]
    return {
        "quick_warm_cache": quick,
        "point_mass_cold_s": walls,
        "point_mass_cold_median_s": statistics.median(walls),
        "point_mass_peak_rss_mb": [r["peak_rss_mb"] for r in pm],
        "breakdown": breakdown(pm[med]["events"]),
        "warm_ab": ab,
        "further": {
            k: {"first_run_s": v["wall_s"], "peak_rss_mb": v["peak_rss_mb"], "breakdown": breakdown(v["events"], top=6)}
            for k, v in further.items()
        },
    }


def markdown(res):
    walls = ", ".join(f"{w:.1f}" for w in res["point_mass_cold_s"])
    out = [
        "## Cold start",
        "",
        "First run of `point_mass` (import, tables, a 0.01 s run-up) in a fresh process from an empty numba "
        f"cache: **{res['point_mass_cold_median_s']:.1f} s** median ({walls} s), peak resident memory "
        f"{max(res['point_mass_peak_rss_mb']):.0f} MB (the run's own process; the integrator compiles meanwhile in "
        "a child process of its own on the second core, about 320 MB more while it lasts).",
        "",
        "A further model's first run finds the integrator in the cache and compiles the model's Jacobian in "
        "the child instead, while its right-hand side, monitor and film outputs compile in the run's own process.",
        "",
    ]
    if res["further"]:
        out += [
            "The first run of each further model, one after the other in the cache the runs above it left (a row "
            "is what its model adds; the rotor runs finite films, whose kernels the finite row compiled):",
            "",
            "| model | first run (s) | peak memory (MB) | compiled functions |",
            "|---|---:|---:|---:|",
        ]
        for k, v in res["further"].items():
            out.append(f"| {k} | {v['first_run_s']:.1f} | {v['peak_rss_mb']:.0f} | {v['breakdown']['functions']} |")
        out.append("")
    ab = res.get("warm_ab")
    if ab:
        w = ab["walls_s"]
        out += [
            f"The warm full `point_mass` run-up (9 s simulated, timed in its process once compiled), this tree's "
            f"processes alternating with those of the tree before the compile-time work (`{ab['baseline'][:10]}`), "
            f"{len(w['this'])} each: {ab['median_s']['this']:.2f} s median ({', '.join(f'{x:.2f}' for x in w['this'])}; "
            f"{ab['steps']['this']:,} steps) against {ab['median_s']['baseline']:.2f} s "
            f"({', '.join(f'{x:.2f}' for x in w['baseline'])}; {ab['steps']['baseline']:,} steps): "
            f"**ratio {ab['ratio']:.2f}**.",
            "",
        ]
    b = res["breakdown"]
    out += [
        f"Where the point mass's compile time goes ({b['compiles']} compilations of {b['functions']} functions, "
        f"{b['total_compile_s']:.1f} s; exclusive time: a function's own typing, lowering and LLVM work, its "
        "callees' counted with them; a function inlined into its callers is compiled again in each):",
        "",
        "| function | compile (s) | signatures | of them literal |",
        "|---|---:|---:|---:|",
    ]
    for d in b["top"]:
        out.append(f"| `{d['function']}` | {d['compile_s']:.2f} | {d['signatures']} | {d['literal_signatures']} |")
    out.append("")
    return "\n".join(out)
