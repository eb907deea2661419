"""The symbolic calculus a model needs before any formulation: time derivatives along the motion
(q' = u), the substitutions of eliminated coordinates and of parameter values, and differentiation
in symengine for large expressions (``Calculus``). Shared by the input stage's checks and by every
formulation of nhstudy.derive."""
from __future__ import annotations

import sympy as sp

from .expr import TIME, sym, vel

__all__ = ["time_derivative", "elimination_subs", "parameter_subs", "Calculus"]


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
    d = sp.diff(expr, t)
    for qi, ui in zip(q, u):
        d += sp.diff(expr, qi) * ui
    if ddq is not None:
        for ui, ai in zip(u, ddq):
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


class Calculus:
    """Differentiation and expansion in symengine (C++), results handed back as sympy expressions
    with the original (real) symbols. sympy's ``diff`` of an expanded n-link Lagrangian took ~25 s at
    n = 10; symengine does it in well under a second. Falls back to sympy without symengine."""

    def __init__(self, symbols):
        self._names = {s.name: s for s in symbols}
        try:
            import symengine as se
        except ImportError:  # pragma: no cover
            se = None
        self.se = se

    def to(self, expr):
        return self.se.sympify(expr) if self.se is not None else sp.sympify(expr)

    def back(self, expr):
        """A symengine result as sympy, every symbol the real one of its name (nhstudy's names are all
        real symbols, ``sym``; symengine hands back plain ones)."""
        if self.se is None:  # pragma: no cover
            return expr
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
