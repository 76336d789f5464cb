"""Loading, checking and packing the shipped film look-up tables.

The tables (built by :mod:`frbfast.builders.film_tables`, shipped in ``tables/`` and installed
as ``frbfast.tables``) are read once per process and checked: kind, layout version, array
shapes against the recorded grid, and the SHA-256 content checksum. A missing, corrupted or
mismatched table raises :class:`TableError`, which names the command that rebuilds it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from . import table_format as tf
from . import table_kernel

REBUILD = "frbfast build-tables"
ACCURACY_TOL = 1e-4  # largest relative error of force and shear integral a table may have (every band)
LOAD_CHECK_SAMPLES = 256  # random states checked against the exact solver when a table is first loaded
_CACHE = {}
_CHECKED = {}


class TableError(RuntimeError):
    """A film table is missing, corrupted or does not match this version of frbfast."""


@dataclass(frozen=True)
class FilmTable:
    """A loaded table: packed arrays for the compiled kernels and the store's metadata."""

    path: str
    packed: np.ndarray  # [meta | data], what the models pass to compiled code as ``tab``
    attrs: dict

    @property
    def meta(self):
        return self.packed[: table_kernel.N_META]

    @property
    def data(self):
        return self.packed[table_kernel.N_META :]

    @property
    def eps_top(self):
        return float(self.meta[table_kernel.M_EPSTOP])

    @property
    def nbytes(self):
        return int(self.data.nbytes)


def default_path():
    """Path of the shipped table store."""
    try:
        return Path(str(resources.files("frbfast.tables").joinpath(tf.DEFAULT_NAME)))
    except ModuleNotFoundError:
        return Path(__file__).resolve().parents[2] / "tables" / tf.DEFAULT_NAME


def load(path=None, accept_inaccurate=False):
    """Load (once per process) and check a table store; the shipped one by default.

    Checks: kind, layout, shapes, the content checksum, and accuracy: LOAD_CHECK_SAMPLES random
    states against the exact solver must agree within ACCURACY_TOL (a table edited and
    re-checksummed fails here). A table that fails is refused with TableError unless
    ``accept_inaccurate`` (the run then says so in its record).
    """
    p = Path(path) if path is not None else default_path()
    key = str(p.resolve())
    if key not in _CACHE:
        _CACHE[key] = _load(p)
    t = _CACHE[key]
    if key not in _CHECKED:
        _CHECKED[key] = verdict(check(t, n=LOAD_CHECK_SAMPLES, seed=1, near_top=LOAD_CHECK_SAMPLES // 4))
    ok, worst = _CHECKED[key]
    if not ok and not accept_inaccurate:
        raise TableError(
            f"film table {str(p)!r}: fails its accuracy check against the exact solver (largest "
            f"relative error {worst:.2e}, tolerance {ACCURACY_TOL:.0e}); rebuild it with `{REBUILD}`, "
            "or accept it explicitly (runup(..., accept_inaccurate_table=True), "
            "frbfast runup --accept-inaccurate-table)"
        )
    return t


def release():
    """Forget the loaded tables (their memory goes back once no result holds them)."""
    _CACHE.clear()


def accuracy(path=None):
    """(passes, largest relative error) of the load-time accuracy check of a loaded table."""
    p = Path(path) if path is not None else default_path()
    load(p, accept_inaccurate=True)
    return _CHECKED[str(p.resolve())]


def verdict(report):
    """(passes, largest relative error) of a :func:`check` report against ACCURACY_TOL."""
    worst = max(max(v["force_max"], v["J_max"]) for v in report.values())
    return bool(worst <= ACCURACY_TOL), float(worst)


def _fail(p, why):
    raise TableError(
        f"film table {str(p)!r}: {why}; rebuild it with `{REBUILD}`" + ("" if p == default_path() else f" --out {p.parent}")
    )


def _load(p):
    if not (p / "zarr.json").exists():
        _fail(p, "not found")
    import zarr

    try:
        g = zarr.open_group(str(p), mode="r")
        attrs = dict(g.attrs)
        arrays = {name: np.asarray(g[name][...]) for name in tf.STORE_DTYPE}
    except Exception as exc:  # noqa: BLE001 - any read failure is a corrupted store
        _fail(p, f"unreadable ({type(exc).__name__}: {exc})")
    if attrs.get("kind") != "frbfast film tables":
        _fail(p, "not a frbfast film table store")
    if attrs.get("layout_version") != table_kernel.LAYOUT_VERSION or attrs.get("builder_version") != tf.BUILDER_VERSION:
        _fail(
            p,
            f"built by layout {attrs.get('layout_version')} / builder {attrs.get('builder_version')}, "
            f"this frbfast needs {table_kernel.LAYOUT_VERSION} / {tf.BUILDER_VERSION}",
        )
    grid = tf.Grid(**attrs["grid"])
    n1, n2, n3 = grid.n_theta, grid.n_a, grid.n_t
    want = {"gamma_max_coef": (n1 + 2, n2 + 2), "main_coef": (n1 + 2, n2 + 2, n3 + 2, 5), "validity": (n1 - 1, n2 - 1, n3 - 1)}
    for name, shape in want.items():
        if arrays[name].shape != shape:
            _fail(p, f"array {name} has shape {arrays[name].shape}, the grid says {shape}")
    if tf.checksum(arrays) != attrs.get("checksum_sha256"):
        _fail(p, "content checksum does not match (corrupted)")
    return pack(p, grid, arrays, attrs)


def pack(p, grid, arrays, attrs):
    meta = np.zeros(table_kernel.N_META)
    meta[table_kernel.M_VERSION] = table_kernel.LAYOUT_VERSION
    meta[table_kernel.M_NTH], meta[table_kernel.M_NA], meta[table_kernel.M_NT] = grid.n_theta, grid.n_a, grid.n_t
    meta[table_kernel.M_THMIN] = math.acos(grid.eps_top)
    meta[table_kernel.M_THMAX] = 0.5 * math.pi
    meta[table_kernel.M_UMIN] = grid.u_min
    meta[table_kernel.M_KAPPA] = grid.kappa
    meta[table_kernel.M_TH0] = grid.theta0
    meta[table_kernel.M_EPSTOP] = grid.eps_top
    table_kernel.derived_meta(meta)
    parts = [arrays["gamma_max_coef"], arrays["main_coef"], arrays["validity"]]
    sizes = [a.size for a in parts]
    meta[table_kernel.M_OFFAUX] = 0
    meta[table_kernel.M_OFFMAIN] = sizes[0]
    meta[table_kernel.M_OFFFLAG] = sizes[0] + sizes[1]
    # filled in place (float64), without a temporary copy of each part
    packed = np.empty(table_kernel.N_META + sum(sizes))
    packed[: table_kernel.N_META] = meta
    o = table_kernel.N_META
    for a, n in zip(parts, sizes):
        packed[o : o + n] = np.asarray(a).reshape(-1)
        o += n
    return FilmTable(path=str(p), packed=packed, attrs=attrs)


def sample_states(n, seed=0, eps_max=0.99, eps_min=0.0):
    """Random (eps, alpha, u = lambda / lambda*) for accuracy checks: alpha uniform, eps uniform,
    u half log-uniform on [1e-6, 1] and half uniform on [0, 1]."""
    rng = np.random.default_rng(seed)
    eps = rng.uniform(eps_min, eps_max, n)
    alpha = rng.uniform(-math.pi, math.pi, n)
    u = np.where(rng.random(n) < 0.5, 10.0 ** rng.uniform(-6, 0, n), rng.uniform(0, 1, n))
    return eps, alpha, u


def errors(table, eps, alpha, u):
    """Relative errors of the force vector (G_n, G_t) and of J, table against exact, at
    lambda = u lambda* (u = 0: the thesis rule).

    State by state through the compiled functions a run's films call themselves
    (:func:`frbfast.film.exact.integrals`, :func:`frbfast.film.table_kernel.integrals_cs`), so that the
    check a first run makes when it loads the table compiles nothing a run would not."""
    from . import exact

    n = np.size(eps)
    ex, tb = np.empty((n, 5)), np.empty((n, 5))
    meta, data = table.meta, table.data
    for i in range(n):
        e, a = float(eps[i]), float(alpha[i])
        lam = float(u[i]) * exact.integrals(e, a, 0.0, ex[i])[0] if u[i] != 0.0 else 0.0
        exact.integrals(e, a, lam, ex[i])
        table_kernel.integrals_cs(meta, data, e, a, math.cos(a), math.sin(a), lam, tb[i], True)
    ef = np.hypot(tb[:, 0] - ex[:, 0], tb[:, 1] - ex[:, 1]) / np.hypot(ex[:, 0], ex[:, 1])
    ej = np.abs(tb[:, 2] - ex[:, 2]) / ex[:, 2]
    return ef, ej


def batch(table, eps, alpha, lam):
    """Table integrals at arrays of (eps, alpha, lambda): (n, 5)."""
    return _batch(
        table.meta,
        table.data,
        np.ascontiguousarray(eps, float),
        np.ascontiguousarray(alpha, float),
        np.ascontiguousarray(lam, float),
    )


def check(table=None, n=100_000, seed=0, near_top=None):
    """Error report of a table against the exact solver over random states (see sample_states).

    Returns a dict of error statistics (max, 99.9th and 99th percentiles) for lambda = 0 and
    lambda > 0 with eps <= 0.99, and for 0.99 < eps <= eps_top, with the worst point's location.
    """
    table = table or load()
    report = {}
    for label, lo, hi in (("eps<=0.99", 0.0, 0.99), ("0.99<eps<=top", 0.99, table.eps_top)):
        m = n if lo == 0.0 else (near_top if near_top is not None else max(n // 10, 1000))
        eps, alpha, u = sample_states(m, seed=seed, eps_min=lo, eps_max=hi)
        for lam_label, uu in (("lambda=0", np.zeros_like(u)), ("lambda>0", u)):
            ef, ej = errors(table, eps, alpha, uu)
            worst = int(np.argmax(np.maximum(ef, ej)))
            report[f"{label} {lam_label}"] = {
                "n": m,
                "force_max": float(ef.max()),
                "force_p999": float(np.quantile(ef, 0.999)),
                "force_p99": float(np.quantile(ef, 0.99)),
                "J_max": float(ej.max()),
                "J_p999": float(np.quantile(ej, 0.999)),
                "J_p99": float(np.quantile(ej, 0.99)),
                "worst_at": {"eps": float(eps[worst]), "alpha": float(alpha[worst]), "u": float(uu[worst])},
            }
    return report


def format_report(report):
    """The --check report as a text table."""
    lines = [
        f"{'band':<28s} {'n':>7s} {'force max':>10s} {'p99.9':>9s} {'p99':>9s} {'J max':>9s} "
        f"{'p99.9':>9s} {'p99':>9s}  worst at (eps, alpha, u)"
    ]
    for k, v in report.items():
        w = v["worst_at"]
        lines.append(
            f"{k:<28s} {v['n']:>7d} {v['force_max']:>10.2e} {v['force_p999']:>9.2e} "
            f"{v['force_p99']:>9.2e} {v['J_max']:>9.2e} {v['J_p999']:>9.2e} {v['J_p99']:>9.2e}  "
            f"({w['eps']:.4f}, {w['alpha']:+.4f}, {w['u']:.2e})"
        )
    return "\n".join(lines)


from numba import njit  # noqa: E402


@njit(cache=True, fastmath=False)
def _batch(meta, data, eps, alpha, lam):
    n = eps.size
    res = np.empty((n, 5))
    for i in range(n):
        table_kernel.integrals(meta, data, eps[i], alpha[i], lam[i], res[i])
    return res
