"""Peak memory of a run-up and of the whole command (the cold start: coldstart_bench)."""

import subprocess
import sys
import tempfile


def _python(code, env=None):
    """Run code in a fresh interpreter outside the repository (so the installed frbfast is used)."""
    return subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True, cwd=tempfile.gettempdir()
    )


QUICK_T_END_S = 0.2  # --quick: the first 0.2 s of the run-up (the harness, not the figures)


def _memory(quick):
    """Peak RSS of a fresh process running the full run-up; run twice, the second counted (the
    first may compile into the numba cache, which costs LLVM memory a user pays once)."""
    t_end = QUICK_T_END_S if quick else 9.0
    # the child's own peak: VmHWM of its address space (Linux). getrusage's ru_maxrss of a process
    # started by subprocess keeps the high-water mark of the parent it was forked from (measured: 736 MB
    # for a 289 MB run after the benchmark process had run the turbocharger section)
    code = (
        "import resource, tempfile, os, frbfast.runup as ru; from frbfast.cases import load_case; "
        f"d = tempfile.mkdtemp(); ru.runup(load_case('point_mass'), t_end={t_end}, dt=1e-5, "
        "out=os.path.join(d, 'r'), progress=False); "
        "hwm = [l.split()[1] for l in open('/proc/self/status') if l.startswith('VmHWM')] "
        "if os.path.exists('/proc/self/status') else []; "
        "print(hwm[0] if hwm else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)"
    )
    for _ in range(1 if quick else 2):  # --quick checks the harness: the suite has compiled already
        r = _python(code)
    return {"t_end_s": t_end, "dt_s": 1e-5, "peak_rss_mb": int(r.stdout.strip().splitlines()[-1]) / 1024}


def _cli_memory(quick):
    """Peak RSS of the whole ``frbfast runup point_mass`` command (integration, film outputs,
    analysis, summary and plots) in a child process: the path a user runs."""
    t_end = QUICK_T_END_S if quick else 9.0
    code = (
        "import resource, subprocess, sys, tempfile, os; d = tempfile.mkdtemp(); "
        f"subprocess.run([sys.executable, '-m', 'frbfast.cli', 'runup', 'point_mass', '--t-end', '{t_end}', "
        "'--out', d, '--quiet'], check=True, stdout=subprocess.DEVNULL); "
        "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)"
    )
    if not quick:
        _python(code)  # the first may compile into the cache
    r = _python(code)
    return {"t_end_s": t_end, "peak_rss_mb": int(r.stdout.strip().splitlines()[-1]) / 1024}


def run(quick=False):
    return {"memory": _memory(quick), "cli_memory": _cli_memory(quick)}


def markdown(res):
    return "\n".join(
        [
            "## Memory",
            "",
            f"Peak resident memory of a {res['memory']['t_end_s']:g} s run-up with output every 1e-5 s "
            f"(fresh process, cache warm): {res['memory']['peak_rss_mb']:.0f} MB (the integration alone).",
        ]
        + (
            [
                "",
                f"Peak resident memory of the whole `frbfast runup point_mass --t-end "
                f"{res['cli_memory']['t_end_s']:g}` (integration, film outputs, analysis, summary, "
                f"plots; cache warm): {res['cli_memory']['peak_rss_mb']:.0f} MB.",
            ]
            if "cli_memory" in res
            else []
        )
    )
