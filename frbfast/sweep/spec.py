"""A sweep's spec: the base case and its runs (variants one at a time, a grid, samples), from TOML
(format: :mod:`frbfast.sweep`)."""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from itertools import product
from pathlib import Path

import numpy as np

from .. import params

OUTPUTS = (
    "jump_speed_rpm",
    "frsr_min",
    "frsr_max",
    "eps_s_max",
    "eps_r_max",
    "eps_s_star_max",
    "peak_pressure_inner_pa",
    "peak_pressure_outer_pa",
)
RUN_KEYS = ("film", "t_end", "dt", "h_min")
MAX_RUNS = 10_000  # runs in one sweep


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep: the base case with these overrides (dict items, sorted)."""

    index: int
    name: str
    base: str
    overrides: tuple
    film: str | None = None
    t_end: float | None = None
    dt: float | None = None
    h_min: float | None = None

    @property
    def run_id(self):
        h = hashlib.sha256(
            json.dumps([self.base, self.overrides, self.film, self.t_end, self.dt, self.h_min], sort_keys=True).encode()
        ).hexdigest()[:10]
        return f"{self.index:04d}-{h}"

    def case(self):
        from ..cases import load_case

        return load_case(self.base, dict(self.overrides))


@dataclass
class SweepSpec:
    """A validated sweep: its runs, the varied parameters and the analysis settings."""

    name: str
    base: str
    runs: list
    parameters: list
    kind: str
    whirl_hz: tuple = (1000.0,)
    base_values: dict = field(default_factory=dict)


def _items(d):
    return tuple(sorted(d.items()))


def load_spec(source):
    """A :class:`SweepSpec` from a TOML file or the name of the bundled study ``sensitivity``."""
    from .. import cases

    bundled = cases.bundled_sections()
    if str(source) in bundled and "variants" in bundled[str(source)]:
        raw = bundled[str(source)]
        data = {"sweep": {"name": str(source), "base": raw["reference"]}, "variants": [dict(v) for v in raw["variants"]]}
    else:
        p = Path(source)
        if not p.is_file():
            raise params.ParameterError(f"sweep spec {str(source)!r}: no such file (or bundled study: sensitivity)")
        data = cases.read_toml(p, "sweep spec")
        data.setdefault("sweep", {}).setdefault("name", p.stem)
        return build_spec(data, root=p.resolve().parent)
    return build_spec(data)


def _absolute_base(base, root):
    """A case file named by a relative path, as an absolute path (beside the spec if it is there, else from
    the current directory), so that a Dask worker in another directory reads the same file; a bundled
    case name as it is."""
    from .. import cases

    if base in cases.bundled_sections():
        return base
    path, section = cases.file_and_section(base)
    for r in ((root,) if root is not None else ()) + (Path.cwd(),):
        if (r / path).exists():
            return str((r / path).resolve()) + (f":{section}" if section else "")
    return base  # not found: the case's own loader says so by name


def build_spec(data, root=None):
    """A :class:`SweepSpec` from the parsed TOML (see the module doc); ``root`` the spec file's directory
    (a relative ``base`` path is looked for there first)."""
    from .. import cases

    sw = dict(data.get("sweep", {}))
    unknown = set(data) - {"sweep", "variants", "grid", "sample"}
    if unknown:
        raise params.ParameterError(
            f"sweep spec: unknown table(s) {', '.join(sorted(unknown))}; allowed: sweep, variants, grid, sample"
        )
    if "base" not in sw:
        raise params.ParameterError('sweep spec: [sweep] needs base = "CASE" (a bundled case or a case file)')
    allowed = {"name", "base", "set", "whirl_hz", *RUN_KEYS}
    bad = set(sw) - allowed
    if bad:
        raise params.ParameterError(
            f"sweep spec: unknown key(s) {', '.join(sorted(bad))} in [sweep]; allowed: {', '.join(sorted(allowed))}"
        )
    base = _absolute_base(str(sw["base"]), root)
    if not isinstance(sw.get("set", {}), dict):
        raise params.ParameterError(
            f"sweep spec: [sweep] set = {sw['set']!r}: expected a table of case keys, set = {{C_inner = 2e-5, ...}}"
        )
    common = dict(sw.get("set", {}))
    run_opts = {k: sw.get(k) for k in RUN_KEYS}
    if run_opts["film"] is not None:
        params.check_choice("film", run_opts["film"], params.METHODS)
    for k in ("t_end", "dt", "h_min"):
        if run_opts[k] is not None:
            run_opts[k] = params.positive(k, run_opts[k], "s")
    wh = sw.get("whirl_hz", [1000.0])
    whirl_hz = tuple(params.positive("whirl_hz", v, "Hz") for v in (wh if isinstance(wh, list) else [wh]))
    combos, kinds = [], []
    if "variants" in data:
        kinds.append("one_at_a_time")
        combos.append(("reference", {}))
        if not isinstance(data["variants"], list) or not all(isinstance(v, dict) for v in data["variants"]):
            raise params.ParameterError("sweep spec: variants must be [[variants]] tables (name = ..., key = value)")
        for i, v in enumerate(data["variants"]):
            v = dict(v)
            combos.append((str(v.pop("name", f"variant {i + 1}")), v))
    if "grid" in data:
        kinds.append("grid")
        g = data["grid"]
        if not isinstance(g, dict):
            raise params.ParameterError(f"sweep spec: grid = {g!r}: expected a [grid] table of key = [values]")
        keys = sorted(g)
        for k in keys:
            if not isinstance(g[k], list) or not g[k]:
                raise params.ParameterError(f"sweep spec: grid {k} = {g[k]!r}: expected a non-empty list of values")
        for vals in product(*(g[k] for k in keys)):
            combos.append(
                (
                    ", ".join(f"{k}={v:g}" if isinstance(v, (int, float)) else f"{k}={v}" for k, v in zip(keys, vals)),
                    dict(zip(keys, vals)),
                )
            )
    if "sample" in data:
        if not isinstance(data["sample"], dict):
            raise params.ParameterError(f"sweep spec: sample = {data['sample']!r}: expected a [sample] table")
        s = dict(data["sample"])
        method = params.check_choice("sample.method", s.pop("method", "lhs"), ("lhs", "montecarlo"))
        n = params.check_int("sample.n", s.pop("n", 10), lo=1, hi=MAX_RUNS)
        seed = params.check_int("sample.seed", s.pop("seed", 0), lo=0)
        kinds.append(method)
        keys = sorted(s)
        lo, hi = [], []
        for k in keys:
            r = s[k]
            if not (isinstance(r, list) and len(r) == 2 and all(params.is_number(x) for x in r) and float(r[0]) < float(r[1])):
                raise params.ParameterError(f"sweep spec: sample {k} = {r!r}: expected a range [lo, hi] with lo < hi")
            lo.append(float(r[0]))
            hi.append(float(r[1]))
        u = _lhs(n, len(keys), seed) if method == "lhs" else np.random.default_rng(seed).random((n, len(keys)))
        x = np.array(lo) + u * (np.array(hi) - np.array(lo))
        for i in range(n):
            combos.append((f"{method} {i + 1}", {k: float(x[i, j]) for j, k in enumerate(keys)}))
    if not combos:
        raise params.ParameterError("sweep spec: no runs: give [[variants]], [grid] or [sample]")
    if len(combos) > MAX_RUNS:
        raise params.ParameterError(
            f"sweep spec: {len(combos):,} runs; a sweep holds at most {MAX_RUNS:,} (split it, "
            "or sample the space: [sample] n = ...)"
        )
    runs = []
    for i, (name, ov) in enumerate(combos):
        opts = dict(run_opts)
        for k in RUN_KEYS:
            if k in ov:
                opts[k] = (
                    params.check_choice("film", ov.pop(k), params.METHODS) if k == "film" else params.positive(k, ov.pop(k), "s")
                )
        runs.append(RunSpec(i, name, base, _items({**common, **ov}), **opts))
    varied = sorted({k for _, ov in combos for k in ov})
    for r in runs:  # every run's case must validate before anything runs
        r.case()
    raw_base, _ = cases.raw_case(base)
    base_values = {k: ({**raw_base, **common}).get(k) for k in varied}
    return SweepSpec(
        name=str(sw.get("name", "sweep")),
        base=base,
        runs=runs,
        parameters=varied,
        kind="+".join(kinds),
        whirl_hz=whirl_hz,
        base_values=base_values,
    )


def _lhs(n, d, seed):
    """Latin hypercube in [0, 1)^d: one sample in each of n strata per dimension (scipy's
    ``scipy.stats.qmc.LatinHypercube``)."""
    from scipy.stats import qmc

    return qmc.LatinHypercube(d=d, seed=seed).random(n)
