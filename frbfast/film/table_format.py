"""The film table store's format, shared by the offline builder (:mod:`frbfast.builders.film_tables`)
and the run-time loader (:mod:`frbfast.film.tables`): its grid, the arrays and their stored dtypes,
the content checksum, the builder version a loader accepts and the store's default name.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass

import numpy as np

BUILDER_VERSION = "4"
DEFAULT_NAME = "film_tables.zarr"
QUANTITIES = ["-s^5 G_n", "-s^4 G_t", "s J", "K_n", "-s K_t"]
# the main coefficients are stored (and used, widened) as float32: their rounding, 6e-8 of the
# coefficient, is well inside the table's tolerance and the validity map is measured with it
STORE_DTYPE = {"gamma_max_coef": "float64", "main_coef": "float32", "validity": "uint8"}


def theta_nodes(eps_top, theta0, n):
    """theta = arccos(eps) nodes with log(theta + theta0) uniform on [arccos(eps_top), pi/2], the end
    nodes exact (both tables' eps axis: dense near eps -> 1)."""
    x = np.linspace(math.log(math.acos(eps_top) + theta0), math.log(0.5 * math.pi + theta0), n)
    th = np.exp(x) - theta0
    th[0], th[-1] = math.acos(eps_top), 0.5 * math.pi
    return th


def parse_fields(cls, text, real_fields):
    """The dataclass ``cls`` from 'name=value,...' (any subset of its fields): ``real_fields`` are
    numbers, fields typed str are words, the others whole numbers; ValueError naming the field otherwise."""
    kw = {}
    for item in filter(None, (s.strip() for s in text.split(","))):
        k, _, v = (s.strip() for s in item.partition("="))
        if k not in cls.__dataclass_fields__:
            raise ValueError(f"--grid: unknown field {k!r}; allowed {', '.join(cls.__dataclass_fields__)}")
        if cls.__dataclass_fields__[k].type in ("str", str):
            kw[k] = v
            continue
        real = k in real_fields
        try:
            kw[k] = float(v) if real else int(v)
        except ValueError:
            raise ValueError(f"--grid: {k} = {v!r}: must be {'a number' if real else 'a whole number'}") from None
    return cls(**kw)


@dataclass(frozen=True)
class Grid:
    """Table grid: node counts on each axis, the eps top and the lambda power map."""

    n_theta: int = 96
    n_a: int = 128
    n_t: int = 112
    eps_top: float = 0.998
    u_min: float = 1e-14
    kappa: float = 5.0
    theta0: float = 0.2
    flag_tol: float = 8e-6

    def axes(self):
        """Node coordinates (theta, a, w) and the u = lambda / lambda* of each w node."""
        th = theta_nodes(self.eps_top, self.theta0, self.n_theta)
        a = np.linspace(0.0, math.pi, self.n_a)
        w = np.linspace(math.log(self.u_min) + self.kappa * self.u_min, self.kappa, self.n_t)
        return th, a, w, self.u_of_w(w)

    def u_of_w(self, w):
        """Invert w = log(u) + kappa u by Newton from below (monotone, convex)."""
        u = np.minimum(np.exp(w), 1.0)
        for _ in range(100):
            f = np.log(u) + self.kappa * u - w
            u = np.clip(u - f / (1.0 / u + self.kappa), 1e-300, 1.0)
        u[-1] = 1.0
        return u

    @classmethod
    def parse(cls, text):
        """'n_theta=64,n_a=64,n_t=128,eps_top=0.998,u_min=1e-14,kappa=5' (any subset)."""
        g = parse_fields(cls, text, ("eps_top", "u_min", "kappa", "theta0", "flag_tol"))
        if min(g.n_theta, g.n_a, g.n_t) < 6 or not 0.5 < g.eps_top < 0.9999 or not 0 < g.u_min < 1e-3 or g.kappa < 0:
            raise ValueError(f"--grid {text!r}: need >= 6 nodes per axis, 0.5 < eps_top < 0.9999, 0 < u_min < 1e-3, kappa >= 0")
        return g


def checksum(arrays, dtypes=None):
    """SHA-256 of every array as stored (name, then little-endian bytes in its store dtype, from
    ``dtypes``: this store's STORE_DTYPE by default)."""
    dtypes = STORE_DTYPE if dtypes is None else dtypes
    h = hashlib.sha256()
    for name in sorted(arrays):
        h.update(name.encode())
        a = np.ascontiguousarray(arrays[name], dtype=np.dtype(dtypes[name]).newbyteorder("<"))
        h.update(memoryview(a).cast("B"))  # no bytes copy of the array
    return h.hexdigest()
