"""numba's on-disk cache of frbfast's compiled functions, keyed on the whole package's source.

numba keys a cached function on the time stamp and size of its own source file only. But a compiled
function holds the machine code of every function it calls (inlined or linked in, from other modules
too) and the module-level constants it reads: after a change to a callee's module (an upgrade of
frbfast over an old cache, an edit in a working copy) numba would load the caller's stale code, with
another module's old array layout in it (wrong numbers, or a crash). :class:`PackageStampLocator`
keys each of frbfast's cached functions on its own file's stamp *and* on a digest of the contents of
every Python file of the package (the library and its table builders), so that any change to them
compiles afresh, while an unchanged package (a fresh clone of the same code included) finds its cache.
Where the cache lives stays numba's choice (``NUMBA_CACHE_DIR``, ``__pycache__`` beside the source,
or the user-wide cache); functions outside frbfast are cached as numba always does.

Importing this module installs the locator (:func:`install`): each subpackage holding compiled
functions imports it first, before it defines any (numba reads the locators when a function is
decorated). The locator goes in front of numba's own locator classes (numba's
``NUMBA_CACHE_LOCATOR_CLASSES`` setting, for this process only: the environment is left alone).
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
from functools import lru_cache

LOCATOR = f"{__name__}.PackageStampLocator"
# numba's own locators, in numba's order (numba.core.caching.CacheImpl._locator_classes), by the names
# its setting takes
NUMBA_LOCATORS = (
    "UserProvidedCacheLocator",
    "InTreeCacheLocator",
    "UserWideCacheLocator",
    "IPythonCacheLocator",
    "ZipCacheLocator",
)


def install():
    """Put :class:`PackageStampLocator` first among the cache locators numba uses in this process
    (idempotent; a locator list set by the user stays behind it)."""
    from numba.core import config

    current = [c.strip() for c in config.CACHE_LOCATOR_CLASSES.split(",") if c.strip()]
    if LOCATOR not in current:
        config.CACHE_LOCATOR_CLASSES = ",".join([LOCATOR] + (current or list(NUMBA_LOCATORS)))


@lru_cache(maxsize=None)
def package_roots():
    """The directories of frbfast's sources: the package and its table builders (``frbfast.builders``,
    which an editable install maps to a directory of its own)."""
    roots = [os.path.dirname(os.path.abspath(__file__))]
    spec = importlib.util.find_spec("frbfast.builders")
    if spec is not None and spec.submodule_search_locations:
        roots += [os.path.abspath(p) for p in spec.submodule_search_locations]
    return tuple(dict.fromkeys(roots))


@lru_cache(maxsize=None)
def package_digest():
    """sha256 (hex) of the relative path and contents of every ``.py`` file under :func:`package_roots`,
    in sorted order: the same for the same code wherever it is installed."""
    h = hashlib.sha256()
    for root in package_roots():
        for dirpath, dirnames, filenames in os.walk(root):
            dirnames[:] = sorted(d for d in dirnames if d != "__pycache__")
            for name in sorted(f for f in filenames if f.endswith(".py")):
                path = os.path.join(dirpath, name)
                h.update(os.path.relpath(path, root).encode() + b"\0")
                with open(path, "rb") as f:
                    h.update(f.read())
                h.update(b"\0")
    return h.hexdigest()


def is_package_source(py_file):
    """True for a source file under one of :func:`package_roots`."""
    path = os.path.abspath(py_file)
    return any(path.startswith(root + os.sep) for root in package_roots())


class PackageStampLocator:
    """A numba cache locator for frbfast's functions: numba's own locator for the file (same place
    in the same order of preference), with the source stamp extended by :func:`package_digest`."""

    def __init__(self, inner):
        self._inner = inner

    @classmethod
    def from_function(cls, py_func, py_file):
        if not is_package_source(py_file):
            return None
        from numba.core import caching

        for name in NUMBA_LOCATORS:
            inner = getattr(caching, name).from_function(py_func, py_file)
            if inner is not None:
                return cls(inner)
        return None

    def get_source_stamp(self):
        return (self._inner.get_source_stamp(), package_digest())

    def __getattr__(self, name):  # ensure_cache_path, get_cache_path, get_disambiguator: numba's own
        return getattr(self._inner, name)


def in_cache(dispatcher, sig):
    """Whether ``dispatcher`` compiled to ``sig`` is in this process already or in numba's on-disk cache
    for this machine and code (True / False), or None where that cannot be told (not a cached numba
    function, or numba's cache not laid out as numba 0.6x lays it out). ``sig`` as the compiling call
    passes it to ``dispatcher.compile`` (numba keys its cache on that: a whole signature such as the
    integrator's CHUNK_SIG, or a tuple of argument types as a call from Python gives, and as a model's
    functions are compiled, :func:`frbfast.integrate.radau.model_signature`). Reads the cache's index only:
    nothing is loaded or compiled.

    It asks numba's cache the question numba asks when it compiles (:meth:`numba.core.caching.Cache.load_overload`:
    the index entry of the signature, this machine's code generator and the function's code)."""
    try:
        args = tuple(sig) if isinstance(sig, tuple) else tuple(sig.args)
        if args in dispatcher.overloads:
            return True
        cache = dispatcher._cache
        if not getattr(cache, "_enabled", False):
            return None
        key = cache._index_key(sig, dispatcher.targetctx.codegen())
        return key in cache._cache_file._load_index()
    except Exception:  # noqa: BLE001 - numba's internals as another numba has them: say "unknown"
        return None


def own_name(tag):
    """A decorator, under ``njit``, for a function a factory defines once per value of a constant it closes
    over (a model's functions per film method): the function gets a name of its own, its name with ``_tag``.

    numba names a compiled function's machine code by its qualified name and a counter of the process that
    compiled it, and finds the code by that name where it hands out the function's address (a first-class
    function: the integrator takes a model's so). Two closures of one factory, loaded from the cache after
    separate processes compiled them, can carry the same name (the counters equal), and the second one loaded
    then gives the first one's address: a run by the film table, after one by the exact solver in the same
    process, ran the exact solver's right-hand side. With the tag in their names they cannot collide, and
    each has cache files of its own."""

    def rename(fn):
        fn.__name__ = f"{fn.__name__}_{tag}"
        fn.__qualname__ = f"{fn.__qualname__}_{tag}"
        return fn

    return rename


install()
