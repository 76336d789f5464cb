"""numba's cache of frbfast's functions is keyed on the whole package's source: a change to any of
its files compiles afresh (a stale caller holding an old callee's code is never loaded), an unchanged
package finds its cache, and functions outside frbfast are cached as numba always does."""

import json
import os
import subprocess
import sys
import tempfile

from frbfast import numba_cache

# a child process: one small cached function of frbfast compiled or loaded, with the package's digest
# as it is ("same") or as after a change to some other file of the package ("changed")
_CHILD = r"""
import json, sys
from frbfast import numba_cache
if sys.argv[1] == "changed":
    numba_cache.package_digest = lambda: "the digest of a package with one file changed"
from frbfast.film import shape
shape.H(0.3, 0.5, 1.0, 0.2)
print(json.dumps({"hits": sum(shape.H.stats.cache_hits.values()), "misses": sum(shape.H.stats.cache_misses.values())}))
"""


def _child(digest, cache):
    r = subprocess.run(
        [sys.executable, "-c", _CHILD, digest],
        capture_output=True,
        text=True,
        check=True,
        cwd=tempfile.gettempdir(),
        env=dict(os.environ, NUMBA_CACHE_DIR=cache),
    )
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_a_change_anywhere_in_the_package_compiles_afresh():
    with tempfile.TemporaryDirectory() as cache:
        assert _child("same", cache) == {"hits": 0, "misses": 1}  # an empty cache: compiled
        assert _child("same", cache) == {"hits": 1, "misses": 0}  # the same package: loaded
        assert _child("changed", cache) == {"hits": 0, "misses": 1}  # its own file unchanged, another one changed
        assert _child("changed", cache) == {"hits": 1, "misses": 0}


def test_the_digest_covers_the_library_and_its_builders_and_nothing_else():
    roots = numba_cache.package_roots()
    import frbfast
    import frbfast.builders

    assert os.path.dirname(os.path.abspath(frbfast.__file__)) in roots
    assert any(os.path.abspath(frbfast.builders.__file__).startswith(r + os.sep) for r in roots)
    assert numba_cache.is_package_source(frbfast.__file__) and not numba_cache.is_package_source(json.__file__)
    assert len(numba_cache.package_digest()) == 64


def test_the_locator_goes_first_once_and_keeps_numbas_own_behind_it():
    from numba.core import config

    numba_cache.install()
    numba_cache.install()
    names = config.CACHE_LOCATOR_CLASSES.split(",")
    assert names[0] == numba_cache.LOCATOR and names.count(numba_cache.LOCATOR) == 1
    assert tuple(names[1:]) == numba_cache.NUMBA_LOCATORS


def test_every_models_functions_have_a_name_per_film_method():
    """The models' per-method functions carry the method in their names (numba_cache.own_name). numba names a
    function's machine code by its qualified name and a counter of the process that compiled it, and finds a
    first-class function's address by that name: two methods' closures of one factory, compiled by separate
    processes into one cache with equal counters, shared one name, and in a process that loaded the exact
    solver's right-hand side first a later run by the film table ran the exact solver's (13 times slower, and
    other numbers: 4,795 steps instead of 4,865 on a 0.2 s window of the point mass)."""
    from frbfast.film import dispatch
    from frbfast.models import frb, point_mass, point_mass_thermal, rotor_frb, rotor_frb_thermal

    methods = (dispatch.METHOD_EXACT, dispatch.METHOD_TABLE, dispatch.METHOD_FINITE)
    for module in (point_mass, point_mass_thermal, rotor_frb, rotor_frb_thermal):
        names = [tuple(f.py_func.__qualname__ for f in module.compiled(m)) for m in methods]
        assert len({n for per in names for n in per}) == len(methods) * len(names[0]), (module.__name__, names)
    for module in (dispatch, frb):  # what Python calls (film.evaluate, the operating point, the linearised films)
        names = [tuple(f.py_func.__qualname__ for f in module.calls_for(m)) for m in methods]
        assert len({n for per in names for n in per}) == len(methods) * len(names[0]), (module.__name__, names)
