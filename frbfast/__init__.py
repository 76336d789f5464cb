"""frbfast: fast nonlinear simulation of floating ring bearings.

Entry points (imported lazily, so ``import frbfast`` stays cheap; the compiled kernels load on
first use):

    frbfast.load_case(name_or_path, overrides)     bundled or TOML case
    frbfast.film.evaluate(...)                     one oil film
    frbfast.equilibrium.solve(case, rpm)           steady operating point
    frbfast.runup.runup(case, ...)                 run-up into a result store
"""

__version__ = "0.1.0"

__all__ = ["load_case", "film", "equilibrium", "runup"]


def __getattr__(name):
    if name == "load_case":
        from .cases import load_case

        return load_case
    if name in ("film", "equilibrium", "runup", "cases", "params", "store"):
        import importlib

        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'frbfast' has no attribute {name!r}")
