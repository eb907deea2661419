"""The symbolic calculus a model needs before any formulation: time derivatives along the motion
(q' = u), the substitutions of eliminated coordinates and of parameter values, and differentiation
in symengine for large expressions (``Calculus``). Shared by the input stage's checks and by every
formulation of nhstudy.derive."""
from __future__ import annotations

import numpy as np
import sympy as sp

from .expr import TIME, sym, vel

__all__ = ["time_derivative", "elimination_subs", "parameter_subs", "Calculus", "numeric_vector"]


def _nodes_exceed(expr, limit) -> bool:
    """True when the expression tree has more than ``limit`` nodes (stops counting there)."""
    for k, _ in enumerate(sp.preorder_traversal(expr)):
        if k >= limit:
            return True
    return False


def time_derivative(expr, q, u, ddq=None, t=TIME):
    """d/dt of an expression of (q, u, t): q' = u, and u' = ddq (or left out when ddq is None).
    Large expressions are differentiated in symengine (sympy's diff of a bicycle's constraint rows
    took seconds each)."""
    expr = sp.sympify(expr)
    if _nodes_exceed(expr, 300):
        calc = Calculus(expr.free_symbols | set(q) | set(u) | {t} | (set(ddq) if ddq is not None else set()))
        e = calc.to(expr)
        d = calc.diff(e, t)
        for qi, ui in zip(q, u):
            d += calc.diff(e, qi) * calc.to(ui)
        if ddq is not None:
            for ui, ai in zip(u, ddq):
                d += calc.diff(e, ui) * calc.to(ai)
        return calc.back(d)
    present = expr.free_symbols       # a derivative by a symbol not in expr is 0: not taken (each walks expr)
    d = sp.diff(expr, t) if t in present else sp.Integer(0)
    for qi, ui in zip(q, u):
        if qi in present:
            d += sp.diff(expr, qi) * ui
    if ddq is not None:
        for ui, ai in zip(u, ddq):
            if ui in present:
                d += sp.diff(expr, ui) * ai
    return d


def elimination_subs(eliminated, q, u) -> dict:
    """{coordinate: its expression, dot(coordinate): the expression's time derivative} for the
    eliminated coordinates (``eliminated``: {name: expression of q and t}; q' = u)."""
    subs = {}
    for name, expr in eliminated.items():
        subs[sym(name)] = expr
        subs[vel(name)] = time_derivative(expr, q, u)
    return subs


def parameter_subs(model, parameters=None) -> dict:
    """{parameter symbol: Float}: the model's values, overridden by ``parameters``."""
    values = dict(model.parameter_values)
    values.update(parameters or {})
    return {sym(k): sp.Float(v) for k, v in values.items()}


try:  # pragma: no cover - depends on the installation
    import symengine as _se
except ImportError:  # pragma: no cover
    _se = None

if _se is not None:
    class _Named(_se.Symbol):
        """A symengine symbol that converts back to the sympy symbol it was made from, assumptions
        and all: results need no renaming pass (which rebuilt every converted expression again)."""

        def __init__(self, name, original):
            super().__init__(name)
            self._original = original

        def _sympy_(self):
            return self._original


class Calculus:
    """Differentiation and expansion in symengine (C++), results handed back as sympy expressions
    with the original (real) symbols. sympy's ``diff`` of an expanded n-link Lagrangian took ~25 s at
    n = 10; symengine does it in well under a second. Falls back to sympy without symengine."""

    def __init__(self, symbols):
        self._names = {s.name: s for s in symbols}
        self.se = _se
        # plain symengine symbol -> one that converts back to the real sympy symbol of its name
        self._named = {_se.Symbol(k): _Named(k, s) for k, s in self._names.items()} if _se is not None else {}

    def to(self, expr):
        if self.se is None:  # pragma: no cover
            return sp.sympify(expr)
        e = self.se.sympify(expr)
        return e.xreplace(self._named) if self._named else e

    def back(self, expr):
        """A symengine result as sympy, every symbol the real one of its name (nhstudy's names are all
        real symbols, ``sym``; symengine hands back plain ones, renamed here, unless they came from
        ``to``)."""
        if self.se is None:  # pragma: no cover
            return expr
        if all(isinstance(s, _Named) for s in getattr(expr, "free_symbols", ())):
            return sp.sympify(expr)
        e = sp.sympify(expr)
        rename = {}
        for s in e.free_symbols:
            want = self._names.get(s.name) or sym(s.name)
            if s != want:
                rename[s] = want
        return e.xreplace(rename) if rename else e

    def diff(self, expr, var):
        """d expr / d var on converted (``to``) objects."""
        return expr.diff(self.to(var))

    def expand(self, expr):
        return self.se.expand(expr) if self.se is not None else sp.expand(expr)


def numeric_vector(args, exprs):
    """f(values) -> 1-D float array of the expressions at one point: symengine's Lambdify (its
    interpreter, built in milliseconds: a bicycle's kinetic energy, where sympy's lambdify took a
    second), or sympy's lambdify without it. For checks at a few sampled states before anything is
    compiled (nhstudy.numeric compiles what is evaluated often)."""
    try:
        import symengine as se
        f = se.Lambdify([se.sympify(a) for a in args], [se.sympify(e) for e in exprs], backend="lambda",
                        real=True)
        return lambda values: np.asarray(f(np.array(values, dtype=float)), dtype=float).ravel()
    except Exception:  # noqa: BLE001 - without symengine, or an expression it cannot take
        g = sp.lambdify(args, list(exprs), "numpy")
        return lambda values: np.array(g(*values), dtype=float).ravel()
