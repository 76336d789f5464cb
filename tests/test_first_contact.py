"""What a new user meets first: a run says what it compiles while it compiles, compiles only its own
model, leaves no empty directory behind a refused input, and names what it prints."""

import io
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import pytest
from numba import njit

from frbfast import compiling
from frbfast.cli import main


def test_a_compilation_is_announced_with_its_label_and_time():
    @njit(cache=False, fastmath=False)
    def fresh(x):
        return x * 2.0 + 1.0

    out = io.StringIO()  # not a terminal: one line, dots, then "done in"
    with compiling.notice(out), compiling.stage("the test kernel"):
        assert fresh(1.0) == 3.0
        time.sleep(compiling.SHOW_AFTER_S + 2 * compiling.TICK_S)  # a compilation shorter than that is not shown
    text = out.getvalue()
    assert text.startswith("compiling the test kernel (first run only; cached for later runs) ...")
    assert " done in " in text and text.endswith(")\n") and "1 function" in text


def test_nothing_is_said_when_nothing_compiles():
    @njit(cache=False, fastmath=False)
    def twice(x):
        return 2.0 * x

    twice(1.0)  # compiled before the notice opens
    out = io.StringIO()
    with compiling.notice(out):
        twice(2.0)
    assert out.getvalue() == ""


def test_labels_name_the_model_a_function_belongs_to():
    assert compiling.label_of("frbfast.models.point_mass") == "the point-mass model"
    assert compiling.label_of("frbfast.models.point_mass_thermal") == "the thermal point-mass model"
    assert compiling.label_of("frbfast.models.rotor_frb") == "the rotor model"
    assert compiling.label_of("frbfast.integrate.radau") == "the integrator"
    assert compiling.label_of("frbfast.film.finite_kernel") == "the finite-film kernels"


def test_a_point_mass_run_does_not_load_the_rotor_models():
    """Each model's kernels compile when a run needs them; choosing the point mass must not import (and
    so never compiles) a rotor model, and no model kernel is compiled before the run asks for it."""
    code = (
        "import sys; import frbfast.runup as ru; from frbfast.cases import load_case; "
        "from frbfast.models import registry; m = registry.model_for(load_case('point_mass')); "
        "print(m.name, 'frbfast.models.rotor_frb' in sys.modules, 'frbfast.models.point_mass_thermal' in "
        "sys.modules, len(m.rhs.signatures), len(m.jac.signatures))"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=tempfile.gettempdir())
    assert r.stdout.split() == ["point_mass", "False", "False", "0", "0"]


_KERNELS_COMPILED = r"""
import json, sys
import numpy as np
from numba import njit
from frbfast.film import dispatch, exact, finite_kernel, packing, rectangle, table_kernel
from frbfast.params import FilmOptions
fp = packing.pack_film(30e-6, 5e-3, 4e-3, 0.01, FilmOptions(), method=sys.argv[1])
method = dispatch.method_of(fp)            # a compile-time constant of film (as a model's functions hold it)

@njit
def film(fp, out):
    motion = dispatch.FilmMotion(1e-5, 0.0, 0.0, 0.0, 1e3, 0.0)
    dispatch.film_outputs(fp, dispatch.NO_TABLE, dispatch.NO_TABLE, motion, out, method)

film(fp, np.empty(dispatch.N_OUT))
print(json.dumps({k: len(f.signatures) for k, f in (("exact", exact.integrals), ("rectangle", rectangle.integrals),
                  ("table", table_kernel.integrals_core), ("finite", finite_kernel.integrals))}))
"""


def _kernels_compiled_by(code, *args):
    """{kernel: signatures compiled} that a fresh process with an empty numba cache reports after running
    ``code`` (its last line of output, JSON)."""
    import json

    with tempfile.TemporaryDirectory() as cache:
        r = subprocess.run(
            [sys.executable, "-c", code, *args],
            capture_output=True,
            text=True,
            check=True,
            cwd=tempfile.gettempdir(),
            env=dict(os.environ, NUMBA_CACHE_DIR=cache),
        )
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_each_film_method_compiles_its_own_kernel_alone():
    """Where the film method is a compile-time constant (as in a model's functions), a film evaluated by the
    rectangle rule compiles the rectangle rule's kernel and none of the others: not the exact solver, not the
    table's, not the finite table's (a fresh process with an empty cache, so that what is compiled is seen:
    a kernel loaded from the cache with its caller is not listed). The rectangle rule, the cheapest kernel to
    compile, stands for every method: the branch on the constant is the same for each."""
    seen = _kernels_compiled_by(_KERNELS_COMPILED, "rectangle")
    assert seen == {"exact": 0, "rectangle": 1, "table": 0, "finite": 0}


_PYTHON_CALLS_COMPILED = r"""
import json, sys
from frbfast import equilibrium, film, linear
from frbfast.cases import load_case
from frbfast.film import exact, finite_kernel, rectangle, table_kernel
from frbfast.models import registry
film.evaluate(clearance=30e-6, length=5e-3, radius=4e-3, viscosity=0.01, dx=1e-5, dy=0.0, w_inner=1e3, method="rectangle")
rectangle_films = {"film": "rectangle", "rectangle_points": 100}
equilibrium.solve(load_case("point_mass", rectangle_films), 50000.0)
linear.linearised(registry.built_case(load_case("turbocharger", dict(rectangle_films, film_model="short"))), 50000.0)
print(json.dumps({k: len(f.signatures) for k, f in (("exact", exact.integrals), ("rectangle", rectangle.integrals),
                  ("table", table_kernel.integrals_core), ("finite", finite_kernel.integrals))}))
"""


def test_calls_from_python_compile_their_film_methods_kernel_alone():
    """A film evaluated from Python (``frbfast.film.evaluate``), the steady operating point and the linearised
    bearings of the Campbell diagram hand their film method to the film functions as a compile-time constant
    too (``dispatch.calls_for``, ``frb.calls_for``): by the rectangle rule they compile its kernel and none of
    the others (a method passed from Python as a value would compile every kernel). A fresh process with an
    empty cache, as above."""
    seen = _kernels_compiled_by(_PYTHON_CALLS_COMPILED)
    assert seen["rectangle"] >= 1 and {k: seen[k] for k in ("exact", "table", "finite")} == {"exact": 0, "table": 0, "finite": 0}


def test_a_refused_input_leaves_no_directory(capsys):
    before = set(os.listdir(tempfile.gettempdir()))
    assert main(["runup", "point_mass", "--dt", "1", "--t-end", "0.5"]) == 2
    assert "dt" in capsys.readouterr().err
    assert set(os.listdir(tempfile.gettempdir())) == before


def test_a_rotor_summary_names_each_frbs_maxima_and_the_film_model():
    from frbfast.analysis.summary_text import format_summary

    peak = lambda v: {"value": v, "rpm": 1000.0}
    maxima = {
        "eps_s": peak(0.5),
        "eps_r": peak(0.4),
        "eps_s_star": peak(0.6),
        "peak_pressure_inner_pa": peak(2e6),
        "peak_pressure_outer_pa": peak(1e6),
    }
    frb = lambda k, e: {
        "frb": k,
        "name": f"bearing {k}",
        "ring_speed_ratio": {"min": 0.2, "max": 0.3},
        "maxima": dict(maxima, eps_s=peak(e)),
    }
    s = {
        "case": "tc",
        "film": "table",
        "film_model": "finite",
        "rpm_range": [0.0, 1000.0],
        "jump_speeds_rpm": [],
        "whirl_ratios": [],
        "ring_speed_ratio": {"min": 0.2, "max": 0.3},
        "maxima": maxima,
        "lines": [],
        "jumps": [],
        "bearings": [frb(1, 0.5), frb(2, 0.7)],
    }
    text = format_summary(s)
    assert "(floating ring bearing; finite-length films, by table)" in text
    assert "max eps_s / eps_r / eps_s*   " not in text  # no unnamed FRB's maxima at the top
    assert "FRB 1 (bearing 1)" in text and "FRB 2 (bearing 2)" in text and "0.700" in text


def test_the_sweep_table_shows_a_dash_for_no_value():
    from types import SimpleNamespace

    from frbfast.sweep.table import format_table

    res = SimpleNamespace(
        spec=SimpleNamespace(whirl_hz=(1000.0,)),
        rows=[
            {
                "name": "a",
                "status": "complete",
                "jump_speed_rpm": np.nan,
                "wr1_at_1000hz": 0.1,
                "wr2_at_1000hz": None,
                "frsr_min": 0.1,
                "frsr_max": 0.2,
                "wall_time_s": 1.0,
            }
        ],
    )
    text = format_table(res)
    assert "nan" not in text.lower() and "None" not in text and " - " in text


def test_the_first_compilation_inside_a_block_calls_its_hook_once():
    @njit(cache=False, fastmath=False)
    def a(x):
        return x + 1.0

    @njit(cache=False, fastmath=False)
    def b(x):
        return x - 1.0

    calls = []
    with compiling.when_compiling(lambda: calls.append(1)):
        a(1.0)
        b(1.0)
    assert calls == [1]
    with compiling.when_compiling(lambda: calls.append(2)):
        a(2.0)  # compiled already: no hook
    assert calls == [1]


def test_the_integrator_compiles_aside_into_the_shared_cache(monkeypatch):
    """The child that compiles the integrator on a first run fills (or finds) numba's cache and exits 0;
    FRBFAST_COMPILE_ASIDE=0 starts none."""
    from frbfast.integrate import radau

    monkeypatch.setenv("FRBFAST_COMPILE_ASIDE", "0")
    assert radau.compile_chunk_aside() is None
    monkeypatch.setenv("FRBFAST_COMPILE_ASIDE", "1")
    child = radau.compile_chunk_aside()
    assert child is not None and child.wait(timeout=600) == 0
    assert radau.compiled_chunk().signatures  # and this process has it, compiled or from the cache


def _aside_model():
    from frbfast.cases import load_case
    from frbfast.models import registry

    return registry.model_for(load_case("point_mass"))


def test_a_first_run_starts_the_integrators_child_at_its_first_compilation(monkeypatch):
    """Where the integrator is not compiled and numba's cache cannot tell whether it holds it, the run's
    first compilation (the film table's load-time check on a first run) starts the integrator's child;
    where the cache says it does not, the child starts at once; where it is compiled already, none
    starts."""
    import types

    from frbfast import runup as ru

    @njit(cache=False, fastmath=False)
    def first(x):
        return 2.0 * x

    model = _aside_model()
    started = []
    monkeypatch.setattr(ru.radau, "compile_chunk_aside", lambda: started.append("child") or "child")
    monkeypatch.setattr(ru, "jacobian_aside", lambda name, method: started.append("jacobian") or "jacobian")
    cache_says = {}  # the integrator's answer (the stand-in below is not hashable); every other: cached
    answer = lambda d, sig: cache_says["integrator"] if d is ru.radau.radau_chunk_kernel else True
    monkeypatch.setattr(ru.numba_cache, "in_cache", answer)
    monkeypatch.setattr(ru.radau, "radau_chunk_kernel", types.SimpleNamespace(signatures=[]))
    cache_says["integrator"] = None
    with ru._compile_aside(model) as aside:
        assert aside == [] and started == []
        first(1.0)  # the first compilation inside the block
        assert aside == [(ru.INTEGRATOR, "child")] and started == ["child"]
    cache_says["integrator"] = False
    with ru._compile_aside(model) as aside:
        assert aside == [(ru.INTEGRATOR, "child")] and started == ["child"] * 2
    started.clear()
    monkeypatch.setattr(ru.radau, "radau_chunk_kernel", types.SimpleNamespace(signatures=["compiled"]))
    with ru._compile_aside(model) as aside:
        first(2.5)
        first(np.ones(2))  # a new signature: compiled, yet no child
    assert aside == [] and started == []


def test_a_first_run_of_a_further_model_compiles_its_jacobian_aside(monkeypatch):
    """Where numba's cache holds the integrator but not the model's Jacobian (a first run of a further
    model), the Jacobian's child starts at once, named by the model and its film method; where the cache
    holds both, or cannot tell, no Jacobian child starts."""
    from frbfast import runup as ru
    from frbfast.models import contract

    model = _aside_model()
    started = []
    monkeypatch.setattr(ru.radau, "compile_chunk_aside", lambda: started.append("integrator") or "integrator")
    monkeypatch.setattr(ru, "jacobian_aside", lambda name, method: started.append((name, method)) or "child")
    cached = {ru.radau.radau_chunk_kernel: True, model.jac: False}
    monkeypatch.setattr(ru.numba_cache, "in_cache", lambda d, sig: cached[d])
    with ru._compile_aside(model) as aside:
        assert aside == [(ru.JACOBIAN, "child")]
    assert started == [("point_mass", contract.method_code(model.case))]
    for jac_cached in (True, None):
        cached[model.jac] = jac_cached
        with ru._compile_aside(model) as aside:
            assert aside == []
    assert len(started) == 1


_PROBE = r"""
import importlib, json, os, subprocess, sys
sys.path.insert(0, sys.argv[1])
from frbfast import numba_cache
from numba import types
mod = importlib.import_module("probe_mod")
sig = types.float64(types.float64)
before = numba_cache.in_cache(mod.twice, sig)
code = (
    f"import sys; sys.path.insert(0, {sys.argv[1]!r}); import probe_mod; from numba import types; "
    "probe_mod.twice.compile(types.float64(types.float64))"
)
subprocess.run([sys.executable, "-c", code], check=True)
after = numba_cache.in_cache(mod.twice, sig)
other = numba_cache.in_cache(mod.twice, types.float32(types.float32))
print(json.dumps([before, after, other, len(mod.twice.signatures), numba_cache.in_cache(len, sig)]))
"""


def test_the_cache_probe_sees_what_another_process_compiled(tmp_path):
    """numba_cache.in_cache: False before another process compiles a cached function, True after it (for
    that signature only), without loading it; None for what is not a numba function."""
    (tmp_path / "probe_mod.py").write_text("from numba import njit\n\n\n@njit(cache=True)\ndef twice(x):\n    return 2.0 * x\n")
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    out = subprocess.run([sys.executable, "-c", _PROBE, str(tmp_path)], env=env, capture_output=True, text=True, check=True)
    assert json.loads(out.stdout.strip().splitlines()[-1]) == [False, True, False, 0, None]


def test_the_jacobians_child_fills_the_shared_cache(monkeypatch):
    """The child that compiles a model's Jacobian on a first run fills (or finds) numba's cache and
    exits 0; FRBFAST_COMPILE_ASIDE=0 starts none."""
    from frbfast import numba_cache
    from frbfast import runup as ru
    from frbfast.integrate import radau
    from frbfast.models import contract

    model = _aside_model()
    method = contract.method_code(model.case)
    monkeypatch.setenv("FRBFAST_COMPILE_ASIDE", "0")
    assert ru.jacobian_aside(model.name, method) is None
    monkeypatch.setenv("FRBFAST_COMPILE_ASIDE", "1")
    child = ru.jacobian_aside(model.name, method)
    assert child is not None and child.wait(timeout=600) == 0
    assert numba_cache.in_cache(model.jac, radau.model_signature(radau.JAC_SIG)) is True


_RUN_THEN_CALL = r"""
import json, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import probe_rhs
from frbfast.integrate import radau
f = probe_rhs.rhs
a = [np.ones(2) for _ in range(5)]
if sys.argv[2] == "run":  # as a run compiles a model's functions (radau.radau_chunk)
    radau.compile_model_functions(f, None, None)
else:  # as a call from Python compiles it
    f(0.5, *a)
print(json.dumps([sum(f.stats.cache_hits.values()), sum(f.stats.cache_misses.values())]))
"""


@pytest.mark.parametrize("first, then", [("run", "call"), ("call", "run")])
def test_a_model_function_a_run_compiled_is_what_a_call_from_python_loads(tmp_path, first, then):
    """A model function compiled for the integrator (radau.compile_model_functions) is cached under the key
    a call from Python with the same arrays looks up, and the other way round: the process that comes second
    loads it from numba's cache and compiles nothing (numba keys its cache on what ``compile`` is given; a
    whole signature with its return type was another key, under which every model function compiled twice)."""
    (tmp_path / "probe_rhs.py").write_text(
        "from numba import njit\n\n\n@njit(cache=True)\ndef rhs(t, y, p, tab, work, dydt):\n    dydt[0] = t * y[0] + p[0]\n"
    )
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    seen = []
    for how in (first, then):
        out = subprocess.run(
            [sys.executable, "-c", _RUN_THEN_CALL, str(tmp_path), how], env=env, capture_output=True, text=True, check=True
        )
        seen.append(json.loads(out.stdout.strip().splitlines()[-1]))
    assert seen == [[0, 1], [1, 0]]  # hits, misses: the first compiles, the second loads


def test_garbage_is_collected_as_each_outermost_compilation_ends(monkeypatch):
    """Inside compiling.collecting() a full collection follows each outermost compilation numba
    performs (a callee compiled inside it is not one), none a call that compiles nothing, none after the
    block."""
    import types

    @njit(cache=False, fastmath=False)
    def inner(x):
        return x * 3.0

    @njit(cache=False, fastmath=False)
    def outer(x):
        return inner(x) + 1.0

    calls = []
    monkeypatch.setattr(compiling, "gc", types.SimpleNamespace(collect=lambda: calls.append(1)))
    with compiling.collecting():
        outer(1.0)  # one outermost compilation (inner compiles inside it)
        assert calls == [1]
        outer(2.0)  # compiled already
        assert calls == [1]
        inner(np.ones(2))  # a new signature: compiled
        assert calls == [1, 1]
    outer(np.ones(2))
    assert calls == [1, 1]
