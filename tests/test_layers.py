"""The package's imports flow one way: a module imports only from its own layer or from layers
below it, and no import closes a cycle. The layer order is written once, here (lowest first):
data flows case -> parameters -> film -> model -> integrator -> store -> results -> analysis ->
plots -> report/CLI, and each stage's module may use what the stages before it define."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LAYERS = [
    [
        "frbfast.stack",
        "frbfast.store_lock",
        "frbfast.store",
        "frbfast.integrate",  # tools that know no physics
        "frbfast.compiling",
        "frbfast.compile_lock",
        "frbfast.compile_aside",
        "frbfast.numba_cache",
        "frbfast.checks",
    ],
    # parameters (a run's settings among them); Dask clients; oils
    ["frbfast.params", "frbfast.run_params", "frbfast.cluster", "frbfast.oils", "frbfast.thermal_params"],
    ["frbfast.cases"],  # TOML cases -> parameters
    ["frbfast.film"],  # one oil film
    ["frbfast.builders"],  # offline table builders (use the films)
    ["frbfast.models"],  # equations of motion
    ["frbfast.equilibrium", "frbfast.thermal"],  # steady operating point (and its thermal state)
    ["frbfast.linear"],  # linearised FRBs, Campbell
    ["frbfast.results"],  # a run's record as objects
    [
        "frbfast.runup",
        "frbfast.validity",
        "frbfast.run_writer",
        "frbfast.run_resume",  # the driver: model -> integrator -> store
        "frbfast.run_stops",
        "frbfast.run_settings",
        "frbfast.run_start",
    ],
    ["frbfast.analysis"],  # spectra, whirl lines, summaries
    ["frbfast.plots", "frbfast.plots_compare", "frbfast.plots_studies"],  # Figures
    ["frbfast.sweep"],  # many run-ups on Dask
    ["frbfast.report"],  # files for people
    ["frbfast.cli", "frbfast"],  # the command and the package's API
]


def _modules():
    """{module name: path} of the package (builders/ installs as frbfast.builders)."""
    out = {}
    for base, pkg in ((ROOT / "frbfast", "frbfast"), (ROOT / "builders", "frbfast.builders")):
        for p in base.rglob("*.py"):
            parts = list(p.relative_to(base).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join([pkg] + parts)] = p
    return out


def _imports(name, path, modules):
    """The frbfast modules that module ``name`` imports (at any depth of its code)."""
    is_pkg = path.name == "__init__.py"
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        targets = []
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".") if is_pkg else name.split(".")[:-1]
                base = base[: len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module
            # "from pkg import mod" imports the module mod; "from pkg import name" the package pkg
            targets = [f"{mod}.{a.name}" if f"{mod}.{a.name}" in modules else mod for a in node.names]
        for t in targets:
            while t and t not in modules:
                t = t.rpartition(".")[0]
            if t and t.startswith("frbfast") and t != name:
                found.add(t)
    return found


def _layer(name):
    best = None
    for i, layer in enumerate(LAYERS):
        for prefix in layer:
            if name == prefix or name.startswith(prefix + "."):
                if best is None or len(prefix) > best[1]:
                    best = (i, len(prefix))
    assert best is not None, f"{name} has no layer: add it to LAYERS"
    return best[0]


def test_no_module_imports_from_a_layer_above_it():
    modules = _modules()
    upward = []
    for name, path in sorted(modules.items()):
        for dep in sorted(_imports(name, path, modules)):
            if dep == "frbfast" and name != "frbfast":
                continue  # the package itself only for its __version__
            if _layer(dep) > _layer(name):
                upward.append(f"{name} (layer {_layer(name)}) imports {dep} (layer {_layer(dep)})")
    assert not upward, "\n".join(upward)


def test_no_import_cycles():
    modules = _modules()
    graph = {n: {d for d in _imports(n, p, modules) if d != "frbfast"} for n, p in modules.items()}
    state, cycles = {}, []

    def visit(n, stack):
        state[n] = 1
        for d in sorted(graph.get(n, ())):
            if state.get(d) == 1:
                cycles.append(" -> ".join(stack[stack.index(d) :] + [d]) if d in stack else f"{n} -> {d}")
            elif d not in state:
                visit(d, stack + [d])
        state[n] = 2

    for n in sorted(graph):
        if n not in state:
            visit(n, [n])
    assert not cycles, "\n".join(cycles)


def test_the_layer_walk_sees_the_imports():
    """The walker itself: it finds a relative, an absolute and a lazy import."""
    modules = _modules()
    assert "frbfast.params" in _imports("frbfast.cases", modules["frbfast.cases"], modules)
    assert "frbfast.film.exact" in _imports("frbfast.builders.film_tables", modules["frbfast.builders.film_tables"], modules)
    assert "frbfast.analysis.verify" in _imports("frbfast.analysis.summary", modules["frbfast.analysis.summary"], modules)


def test_every_package_directory_is_installed():
    """pyproject.toml lists each package explicitly: a new subpackage left out would be missing
    from a plain install (the editable one would hide it)."""
    import tomllib

    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {
        ".".join(("frbfast",) + p.parent.relative_to(ROOT / "frbfast").parts).rstrip(".")
        for p in (ROOT / "frbfast").rglob("__init__.py")
    }
    found = {f[:-1] if f.endswith(".") else f for f in found} | {"frbfast.builders", "frbfast.tables"}
    assert found <= listed, sorted(found - listed)
