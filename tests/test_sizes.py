"""Sizes a newcomer can hold: no module over MODULE_MAX_LINES lines, no function over FUNCTION_MAX_LINES.
The modules and functions still over are listed with why; the lists may only shrink (an entry that fits
now fails the test until it is taken off)."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODULE_MAX_LINES = 450
FUNCTION_MAX_LINES = 150
MODULES_OVER = {}
FUNCTIONS_OVER = {}


def _sources():
    for base in ("frbfast", "builders"):
        for p in sorted((ROOT / base).rglob("*.py")):
            yield p.relative_to(ROOT).as_posix(), p.read_text()


def test_modules_and_functions_are_small():
    long_modules, long_functions = {}, {}
    for name, text in _sources():
        n = text.count("\n")
        if n > MODULE_MAX_LINES:
            long_modules[name] = n
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = node.end_lineno - node.lineno + 1
                if length > FUNCTION_MAX_LINES:
                    long_functions[f"{name}:{node.name}"] = length
    assert set(long_modules) <= set(MODULES_OVER), {k: v for k, v in long_modules.items() if k not in MODULES_OVER}
    assert set(long_functions) <= set(FUNCTIONS_OVER), long_functions
    assert set(MODULES_OVER) <= set(long_modules), f"fits now, take it off MODULES_OVER: {set(MODULES_OVER) - set(long_modules)}"
    assert set(FUNCTIONS_OVER) <= set(long_functions), set(FUNCTIONS_OVER) - set(long_functions)


def _private(attr):
    return attr.startswith("_") and not attr.startswith("__")


def test_no_module_uses_another_modules_private_names():
    """``from x import _name`` and ``module._name`` across the package's modules: a private name is its
    module's own (the modules a file imports by name are the ones whose attributes are checked)."""
    found = []
    for name, text in _sources():
        tree = ast.parse(text)
        modules = set()  # names this file binds to a module of the package
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                found += [f"{name}: from {node.module} import {a.name}" for a in node.names if _private(a.name)]
                if node.level or (node.module or "").startswith("frbfast"):
                    modules |= {a.asname or a.name for a in node.names}
            elif isinstance(node, ast.Import):
                modules |= {a.asname or a.name.split(".")[0] for a in node.names if a.name.startswith("frbfast")}
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.Attribute)
                and _private(node.attr)
                and isinstance(node.value, ast.Name)
                and node.value.id in modules
            ):
                found.append(f"{name}:{node.lineno}: {node.value.id}.{node.attr}")
    assert not found, found
