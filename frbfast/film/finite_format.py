"""The finite-length film table's format, shared by its builder (:mod:`frbfast.builders.finite_tables`)
and its loader (:mod:`frbfast.film.finite_tables`): grid, arrays, stored dtypes, checksum, name.

The nodes hold the finite film's integrals as ratios to the short film's at the same (eps, alpha,
lambda), complex for the two vectors (force G = G_n + i G_t, drag K = K_n + i K_t); the splines
interpolate the peak as that ratio and the force, J and the drag as the finite film's own values
scaled by powers of s (docs/frb-model.md section 9: near eps -> 1 the force ratio is not smooth in
alpha; and a run then needs nothing of the short film's table but its min g).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import table_format

BUILDER_VERSION = "5"
READS = ("2", "3", "4", "5")  # builder versions the loader reads: 2 and 3 have the quadratic v map (2: uniform);
# 5: the shear integrals over the full-film region wherever it lies (4 and older: a band about the mid-plane)
DEFAULT_NAME = "finite_film_tables.zarr"
MAIN = ["Re R_G", "Im R_G", "R_J", "Re R_K", "Im R_K", "R_peak"]  # node values at (L/D, theta, a, v)
AUX = ["log lambda*_f", "Re R_G_full", "Im R_G_full"]  # node values at (L/D, theta, a)
# what the splines interpolate: the peak as the ratio above; the force, J and the drag as the finite film's
# own values scaled by s^FORCE_POWER, s^J_POWER and s^DRAG_POWER (s = sqrt(1 - eps^2)): near eps -> 1 the
# short film's force varies with alpha far faster than the finite film's, so their ratio is not smooth
# there; J_f ~ 1/s there (measured on the nodes: local slopes -0.85 .. -1.05 in log s)
MAIN_SPLINE = ["Re s^p G_f", "Im s^p G_f", "s J_f", "Re s K_f", "Im s K_f", "R_peak"]
AUX_SPLINE = ["log lambda*_f", "Re s^p G_f,full", "Im s^p G_f,full"]
MAIN_FORCE = (0, 1)  # the force's columns in MAIN_SPLINE and AUX_SPLINE (the L/D interpolant takes
AUX_FORCE = (1, 2)  # its inverse: frbfast.film.finite_tables)
FORCE_POWER = 4.0
DRAG_POWER = 1.0
J_POWER = 1.0
N_MAIN = len(MAIN)
N_AUX = len(AUX)
STORE_DTYPE = {
    "main_coef": "float64",
    "aux_coef": "float64",
    "main_nodes": "float64",
    "aux_nodes": "float64",
    "richardson_force": "float64",
    "done": "uint8",
}


V_MAPS = ("asinh", "quadratic")  # the v axis's node maps: finite_kernel.V_ASINH, V_QUADRATIC


# what the shipped table's build took: (its film states, minutes, worker processes on a 2-core machine)
SHIPPED_BUILD = (88704, 70.6, 2)


def build_estimate(grid, workers, reused_rows=0):
    """What a build of ``grid`` costs, in words: its film states and the time the shipped table's build
    scales to (in proportion to the states left to solve, inversely to the workers up to the machine's
    cores); ``reused_rows`` (L/D, theta) rows copied from another table are not solved."""
    import os

    n = grid.n_ld * grid.n_theta * grid.n_a * grid.n_v
    todo = n - reused_rows * grid.n_a * grid.n_v
    n0, minutes0, workers0 = SHIPPED_BUILD
    cores = min(workers, os.cpu_count() or 1)
    est = minutes0 * todo / n0 * workers0 / max(cores, 1)
    solved = f"{n - todo:,} of them copied from the reused table, the other {todo:,}" if reused_rows else "each"
    return (
        f"finite table: {n:,} film states (L/D {grid.ld_min:g} .. {grid.ld_max:g}, {grid.n_ld} nodes), {solved} "
        f"solved on two grids; the shipped table's {n0:,} took {minutes0:.0f} minutes on {workers0} workers of 2 cores, "
        f"so about {est:.0f} minutes with {workers} worker{'s' if workers > 1 else ''} here (resumable: an "
        "interrupted build goes on where it stopped)"
    )


@dataclass(frozen=True)
class FiniteGrid:
    """Nodes of the finite table: L/D uniform on [ld_min, ld_max]; theta = arccos(eps) with
    log(theta + theta0) uniform on [arccos(eps_top), pi/2]; a = |alpha| uniform on [0, pi];
    v = sqrt(lambda / lambda*_f) on [0, 1] (lambda*_f the finite film's cavitation onset), its nodes
    uniform in a coordinate y (:func:`v_nodes`; v_map "asinh" with the scales v_end0 at v = 0 and
    v_end1 at v = 1, or builder version 3's "quadratic" with its slope v_slope0 at v = 0); the
    reference solver's grid (n_psi x n_zeta, Richardson against half of it)."""

    ld_min: float = 0.25
    ld_max: float = 1.5
    n_ld: int = 8
    n_theta: int = 16
    n_a: int = 33
    n_v: int = 21
    v_map: str = "asinh"
    v_end0: float = 0.001
    v_end1: float = 0.015
    v_slope0: float = 0.1
    eps_top: float = 0.99
    theta0: float = 0.2
    n_psi: int = 256
    n_zeta: int = 32

    def axes(self):
        """Node coordinates (L/D, theta, a, v)."""
        return (
            np.linspace(self.ld_min, self.ld_max, self.n_ld),
            table_format.theta_nodes(self.eps_top, self.theta0, self.n_theta),
            np.linspace(0.0, math.pi, self.n_a),
            v_nodes(self),
        )

    def v_map_parameters(self):
        """(kind, a, b, c, d) of :func:`frbfast.film.finite_kernel.v_coordinate` for this grid's v map."""
        from . import finite_kernel

        if self.v_map == "asinh":
            d = math.asinh(1.0 / self.v_end1)
            return finite_kernel.V_ASINH, self.v_end0, self.v_end1, math.asinh(1.0 / self.v_end0) + d, d
        return finite_kernel.V_QUADRATIC, self.v_slope0, 0.0, 0.0, 0.0

    @classmethod
    def parse(cls, text):
        """'n_ld=7,n_theta=12,...' (any subset of the fields)."""
        g = table_format.parse_fields(cls, text, ("ld_min", "ld_max", "eps_top", "theta0", "v_slope0", "v_end0", "v_end1"))
        rules = [
            (min(g.n_ld, g.n_theta, g.n_a, g.n_v) >= 4, "n_ld, n_theta, n_a, n_v", ">= 4 nodes per axis"),
            (0.05 <= g.ld_min < g.ld_max <= 4.0, "ld_min, ld_max", "0.05 <= ld_min < ld_max <= 4"),
            (0.5 < g.eps_top <= 0.995, "eps_top", "0.5 < eps_top <= 0.995"),
            (g.n_psi >= 32 and g.n_psi % 2 == 0, "n_psi", "n_psi >= 32, even"),
            (g.n_zeta >= 4 and g.n_zeta % 4 == 0, "n_zeta", "n_zeta >= 4, a multiple of 4"),
            (g.v_map in V_MAPS, "v_map", f"one of {', '.join(V_MAPS)}"),
            (0.01 <= g.v_slope0 <= 1.0, "v_slope0", "0.01 <= v_slope0 <= 1"),
            (1e-4 <= g.v_end0 <= 1.0 and 1e-4 <= g.v_end1 <= 1.0, "v_end0, v_end1", "each in [1e-4, 1]"),
        ]
        bad = [
            f"{names} ({', '.join(f'{n} = {getattr(g, n)!r}' for n in names.split(', '))}): need {need}"
            for ok, names, need in rules
            if not ok
        ]
        if bad:
            raise ValueError(f"--grid {text!r}: " + "; ".join(bad))
        return g


def v_nodes(grid):
    """The v nodes: where the map's coordinate y (:func:`frbfast.film.finite_kernel.v_coordinate`,
    which the run-time kernel evaluates) takes the uniform values k / (n_v - 1). The quadratic map
    v = c y + (1 - c) y^2 is inverted in closed form; the asinh map (no closed-form inverse this way
    round) by bisection to the last bit, so the kernel maps every node back to its y within rounding."""
    y = np.linspace(0.0, 1.0, grid.n_v)
    if grid.v_map == "quadratic":
        return grid.v_slope0 * y + (1.0 - grid.v_slope0) * y * y
    from . import finite_kernel

    p = grid.v_map_parameters()
    coord = finite_kernel.v_coordinate.py_func
    out = y.copy()
    for k in range(1, grid.n_v - 1):
        lo, hi = 0.0, 1.0
        while True:
            mid = 0.5 * (lo + hi)
            if mid in (lo, hi):
                break
            lo, hi = (mid, hi) if coord(mid, *p)[0] < y[k] else (lo, mid)
        out[k] = lo if abs(coord(lo, *p)[0] - y[k]) <= abs(coord(hi, *p)[0] - y[k]) else hi
    return out


def grid_of(attrs):
    """The grid a stored table records (``attrs["grid"]``): builder versions 2 and 3 have the
    quadratic v map (version 2 its uniform case, v_slope0 = 1)."""
    fields = dict(attrs["grid"])
    if "v_map" not in fields:
        fields["v_map"] = "quadratic"
        fields.setdefault("v_slope0", 1.0)
    return FiniteGrid(**fields)


def checksum(arrays):
    """SHA-256 of the arrays as stored (see :func:`frbfast.film.table_format.checksum`)."""
    return table_format.checksum(arrays, STORE_DTYPE)


def grid_checksum(attrs):
    """SHA-256 of what places the table's values: its grid (``attrs["grid"]``) and its recorded v nodes, as
    canonical JSON. Held beside the content checksum, so that an edited grid attribute (its L/D range,
    its maps) is refused as a damaged table instead of moving every value to another state."""
    import hashlib
    import json

    placing = {"grid": attrs.get("grid"), "v_nodes": attrs.get("v_nodes")}
    return hashlib.sha256(json.dumps(placing, sort_keys=True).encode()).hexdigest()
