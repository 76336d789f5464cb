"""A first run's compiling on the machine's other core: a child process compiles into numba's cache
what the run needs next, while the run's own process compiles the rest; the run then loads it from the
cache (same machine, same code: what it loads is what it would have compiled).

numba compiles on one core. A first run whose integrator is not compiled yet has the integrator
compiled aside (:func:`frbfast.integrate.radau.compile_chunk_aside`); a first run of a further model,
whose integrator the cache holds already, has the model's Jacobian compiled aside
(:func:`frbfast.runup.compile_jacobian`), the largest of a model's functions, while its right-hand
side, monitor and film outputs compile in the run's own process.

``FRBFAST_COMPILE_ASIDE=0`` in the environment turns this off (a machine whose other cores are busy:
everything then compiles in the run's own process).
"""

from __future__ import annotations

import os
import subprocess
import sys


def child(code):
    """A child Python process running ``code`` (its output discarded), or None where compiling aside is
    turned off or no process can be started."""
    if os.environ.get("FRBFAST_COMPILE_ASIDE", "1").strip() == "0":
        return None
    try:
        return subprocess.Popen(
            [sys.executable, "-c", code],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    except OSError:
        return None
