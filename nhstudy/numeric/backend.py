"""Turn symbolic expressions into fast numeric callables: one flat float vector out per call.

Backends, best first (``NHSTUDY_BACKEND`` or the ``backend`` argument picks one):
  ``llvm``     symengine ``Lambdify(backend='llvm', cse=True)``: machine code through LLVM
  ``lambda``   symengine ``Lambdify(backend='lambda', cse=True)``: symengine's own evaluator
  ``numpy``    ``sympy.lambdify(modules='numpy', cse=True)``: the fallback without symengine
  ``c``        llvm (or lambda) for every vector, and the right-hand side of a NumericProblem as one C
               function built with the machine's C compiler (numeric/native.py); never the default:
               only where ``NHSTUDY_BACKEND=c`` or ``backend="c"`` asks for it
Measured (benchmarks/backends.py, n-link rhs core): llvm is the fastest to evaluate; see the report.
"""
from __future__ import annotations

import os

import numpy as np
import sympy as sp

__all__ = ["Compiled", "compile_vector", "available_backends", "default_backend", "to_symengine",
           "vector_backend", "symengine_vector", "check_backend"]

try:  # pragma: no cover - depends on the installation
    import symengine as se
except ImportError:  # pragma: no cover
    se = None


def _llvm_works() -> bool:
    if se is None:
        return False
    try:
        x = se.Symbol("x")
        f = se.Lambdify([x], [x * x], backend="llvm", cse=True)
        return float(f([3.0])[0]) == 9.0
    except Exception:  # pragma: no cover - symengine built without LLVM
        return False


_LLVM = None      # probed on first use, not at import


def available_backends() -> tuple:
    global _LLVM
    if _LLVM is None:
        _LLVM = _llvm_works()
    out = []
    if _LLVM:
        out.append("llvm")
    if se is not None:
        out.append("lambda")
    out.append("numpy")
    return tuple(out)


def check_backend(name: str, origin: str) -> str:
    """``name`` if this machine has that backend; a ValueError that says what is missing otherwise."""
    if name == "c":
        from .native import native_unavailable
        why = native_unavailable()          # symengine, a compiler and the headers
        if why:
            raise ValueError(f"{origin}: the c backend is not available here: {why}; "
                             f"available: {', '.join(available_backends())}")
        return name
    if name not in available_backends():
        raise ValueError(f"{origin}: the backend {name!r} is not available here; "
                         f"available: {', '.join(available_backends())}, c")
    return name


def vector_backend(name: str) -> str:
    """The backend that compiles plain vectors for ``name`` (``c`` compiles them through symengine)."""
    if name == "c":
        return "llvm" if "llvm" in available_backends() else "lambda"
    return name


def default_backend() -> str:
    wanted = os.environ.get("NHSTUDY_BACKEND")
    if wanted:
        return check_backend(wanted, f"NHSTUDY_BACKEND={wanted!r}")
    return available_backends()[0]


def symengine_vector(args, exprs):
    """(renamed arguments, expressions) in symengine, as the llvm and lambda backends compile them:
    symengine's CSE names its temporaries x0, x1, ... and would silently confuse them with a user's
    coordinate called x1, so the arguments are renamed: a[0], a[1], ..., the names the c backend's
    code reads them by (renaming after the CSE-friendly build costs symengine's CSE minutes)."""
    sargs = [se.Symbol(f"a[{i}]") for i in range(len(args))]
    rename = {se.sympify(a): s for a, s in zip(args, sargs)}
    return sargs, [_resolve_derivatives(se.sympify(e)).xreplace(rename) for e in exprs]


def to_symengine(expr):
    """A sympy expression (or nested list of them) as symengine objects."""
    if isinstance(expr, (list, tuple)):
        return [to_symengine(e) for e in expr]
    return se.sympify(expr)


def _resolve_derivatives(e):
    """symengine leaves the derivatives of Abs and sign unevaluated (Derivative(abs(f), x)), which no
    backend compiles: d|f|/dx = sign(f) df/dx, and d sign(f)/dx = 0 (everywhere but where f = 0,
    a set the integrators never rest on)."""
    for _ in range(8):
        found = e.atoms(se.Derivative) if hasattr(e, "atoms") else ()
        if not found:
            return e
        subs = {}
        for d in found:
            f, variables = d.args[0], d.args[1:]
            kind = type(f).__name__
            if kind == "Abs":
                out = se.sign(f.args[0]) * f.args[0].diff(variables[0])
            elif kind in ("sign", "Sign"):
                out = se.Integer(0)
            else:
                raise ValueError(f"the equations contain the derivative {d}, which cannot be compiled")
            for v in variables[1:]:
                out = out.diff(v)
            subs[d] = out
        e = e.xreplace(subs)
    raise ValueError(f"the equations contain derivatives that cannot be resolved for compiling: {e}")


class Compiled:
    """``f(args) -> 1-D float array`` of the expressions, flattened in order.

    ``args`` is a 1-D array of the argument values, or a 2-D array (one row per point) for which
    the result is 2-D (one row per point).
    """

    def __init__(self, args, exprs, backend: str | None = None):
        self.backend = vector_backend(check_backend(backend, "compile") if backend else default_backend())
        self.nargs = len(args)
        self.size = len(exprs)
        if self.size == 0:
            self._f = None
        elif self.backend in ("llvm", "lambda"):
            sargs, sexprs = symengine_vector(args, exprs)
            self._f = se.Lambdify(sargs, sexprs, backend=self.backend, cse=True, real=True)
        elif self.backend == "numpy":
            pargs = [sp.Dummy(f"a{i}") for i in range(len(args))]
            by_name = {a.name: d for a, d in zip(args, pargs)}

            def renamed(e):   # by name: expressions may come back from symengine without assumptions
                e = sp.sympify(e)
                return e.xreplace({s: by_name[s.name] for s in e.free_symbols if s.name in by_name})
            self._f = sp.lambdify([pargs], [renamed(e) for e in exprs], modules="numpy", cse=True)
        else:
            raise ValueError(f"unknown backend {self.backend!r}; expected one of {', '.join(available_backends())}")

    @property
    def raw(self):
        """symengine's ``unsafe_real(values, out)`` (one point, no checks), or None (numpy)."""
        return self._f.unsafe_real if self._f is not None and self.backend in ("llvm", "lambda") else None

    def into(self, values, out):
        """Fast path for one point: ``values`` a contiguous float64 vector of length ``nargs``, ``out``
        one of length ``size``; no checks (symengine's ``unsafe_real``, ~0.5 us instead of ~4 us)."""
        if self._f is not None and self.backend in ("llvm", "lambda"):
            self._f.unsafe_real(values, out)
        else:
            out[:] = self(values)
        return out

    def __call__(self, values):
        values = np.asarray(values, dtype=float)
        if self._f is None:
            return np.zeros(values.shape[:-1] + (0,))
        if self.backend == "numpy":
            if values.ndim == 1:
                return np.array(self._f(values), dtype=float).reshape(self.size)
            cols = self._f(values.T)
            return np.stack([np.broadcast_to(np.asarray(c, dtype=float), values.shape[:1]) for c in cols], axis=-1)
        out = self._f(values)
        return out.reshape(values.shape[:-1] + (self.size,))


def compile_vector(args, exprs, backend: str | None = None) -> Compiled:
    return Compiled(args, list(exprs), backend)
