"""nhstudy: a study runner for constrained mechanical systems.

The public names are imported on first use, so that the command line starts without the symbolic
and numeric libraries (an unchanged study replayed from the cache never loads them)."""
import importlib as _importlib
import sys as _sys
import time as _time
import types as _types

# when nhstudy began to load: a run from the command line counts what came before its first stage
# (the imports, the replay check) as its "startup" timing
LOADED_AT = _time.perf_counter()

__version__ = "0.1.0"

_PUBLIC = {"load_system": "input.model", "Model": "input.model", "derive": "derive", "Equations": "derive",
           "InputError": "core.errors", "NHStudyError": "core.errors", "Problem": "core.errors", "compile": "numeric",
           "NumericProblem": "numeric", "SingularSystemError": "numeric", "grade": "grading",
           "load_assignment": "grading", "run_study": "pipeline.run", "SimResult": "simulate.driver"}

__all__ = ["__version__", "simulate", *_PUBLIC]


def __getattr__(name):
    if name == "simulate":              # the subpackage, callable as nhstudy.simulate.api.simulate
        return _importlib.import_module(".simulate", __name__)
    if name in _PUBLIC:
        value = getattr(_importlib.import_module(f".{_PUBLIC[name]}", __name__), name)
        if name != "derive":            # nhstudy.derive is also the subpackage: see _Package
            globals()[name] = value
        return value
    raise AttributeError(f"module 'nhstudy' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_PUBLIC) | {"simulate"})


class _Package(_types.ModuleType):
    """``nhstudy.derive`` is the function ``derive`` (as ``from nhstudy import derive`` has always
    given), even once the import system has set the attribute to the subpackage of that name."""

    def __getattribute__(self, name):
        value = super().__getattribute__(name)
        if name == "derive" and isinstance(value, _types.ModuleType):
            return value.derive
        return value


_sys.modules[__name__].__class__ = _Package
