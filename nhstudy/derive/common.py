"""From a Model to the reduced symbolic pieces every formulation starts from."""
from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from ..input.expr import TIME, sym, vel
from ..input.budget import fast_ops, working_on  # noqa: F401 (fast_ops: the derivation's size gate)
from ..input.calculus import (Calculus, _nodes_exceed, elimination_subs, parameter_subs,  # noqa: F401
                             time_derivative)

__all__ = ["Reduced", "reduce_model", "tidy", "once", "time_derivative", "elimination_subs", "parameter_subs", "Calculus",
           "bracket_applicability"]


def _reduce_trig_squares(expr, f=sp.sin, g=sp.cos):
    """f(a)**k -> f(a)**(k % 2) * (1 - g(a)**2)**(k // 2) for integer k >= 2, with (f, g) = (sin, cos)
    or (cos, sin): exact, and after expansion it collapses sin^2 + cos^2."""
    def is_power(e):
        return e.is_Pow and isinstance(e.base, f) and e.exp.is_Integer and e.exp >= 2

    def rewrite(e):
        k, a = int(e.exp), e.base.args[0]
        return f(a) ** (k % 2) * (1 - g(a) ** 2) ** (k // 2)
    return expr.replace(is_power, rewrite) if expr.has(f) else expr


def _size(expr):
    return sp.count_ops(expr)


# rational expressions up to this many operations are cancelled (multivariate gcds: cancel took ~1 s
# each on the disc's closed-form accelerations); larger ones are only expanded
CANCEL_LIMIT = 150
# an expansion is tried only when it stays within this factor of the expression's size (measured
# first with symengine's expand, ~100x faster than sympy's): products of sums of trigonometric
# terms in 3-D rigid bodies expand by factors of 20 and more, and took minutes in sympy
EXPANSION_GROWTH = 3


EXPANSION_CEILING = 100_000       # estimated terms past which nothing is multiplied out (symengine's
                                  # expand is C++: no time limit can stop it)


def _affordable(expr, factor: int = 1) -> bool:
    """Whether multiplying out ``expr`` (``factor`` times over) stays under EXPANSION_CEILING terms."""
    from ..input.budget import expanded_terms
    return expanded_terms(expr, EXPANSION_CEILING + 1) * factor <= EXPANSION_CEILING


def _expansion_small(expr, ops) -> bool:
    if not _affordable(expr):
        return False
    try:
        import symengine as se
    except ImportError:  # pragma: no cover
        return True
    try:
        return se.count_ops(se.expand(se.sympify(expr))) <= EXPANSION_GROWTH * ops + 50
    except (RuntimeError, TypeError, ValueError):  # pragma: no cover - symengine cannot take it
        return True


def once(function):
    """``function`` of one hashable argument, computed once per distinct argument (equal entries of a
    matrix, such as the two halves of a symmetric mass matrix, are tidied once)."""
    memo = {}

    def cached(arg):
        if arg not in memo:
            memo[arg] = function(arg)
        return memo[arg]
    return cached


def tidy(expr, limit: int = 400):
    """A readable, exactly equal form, cheaply: the smallest of the expression itself, its expansion
    with sin^2 = 1 - cos^2 applied, and (for rational functions) the cancelled form of that.

    ``sp.simplify`` (trigsimp in particular) took tens of seconds on the bundled systems and is not
    used; expressions above ``limit`` operations are returned as they are."""
    expr = sp.sympify(expr)
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(once(lambda e: tidy(e, limit)))
    if expr.is_Atom:
        return expr
    if _nodes_exceed(expr, 2 * limit) or fast_ops(expr) > limit:
        return expr
    ops = _size(expr)
    if ops == 0 or ops > limit:
        return expr
    sized = [(ops, expr)]          # (count_ops, candidate): each candidate's size counted once

    def add(candidate):
        sized.append((_size(candidate), candidate))
    try:
        if ops <= CANCEL_LIMIT and any(p.exp.is_negative for p in expr.atoms(sp.Pow)):
            # rational: cancel, reduce sin^2 (or cos^2) in the expanded numerator and denominator,
            # cancel again so that factors equal only through sin^2 + cos^2 = 1 go away
            first = sp.cancel(expr)
            add(first)
            for f, g in ((sp.sin, sp.cos), (sp.cos, sp.sin)):
                if first.has(f):
                    add(sp.cancel(_reduce_trig_squares(first, f, g)))
        elif _expansion_small(expr, ops):
            expanded = sp.expand(expr)
            add(expanded)
            for f, g in ((sp.sin, sp.cos), (sp.cos, sp.sin)):
                if expanded.has(f):
                    reduced = _reduce_trig_squares(expanded, f, g)
                    if reduced is not expanded:   # no f**2 in it: expanding it again gives `expanded`
                        add(sp.expand(reduced))
    except (RecursionError, NotImplementedError, sp.PolynomialError):  # pragma: no cover
        pass
    size, best = min(sized, key=lambda c: c[0])     # the first of the smallest, the input on a tie
    if best is not expr:
        factored = sp.factor_terms(best)
        if _size(factored) <= size:
            best = factored
    return best


@dataclass(frozen=True)
class Reduced:
    """The system written in the coordinates that remain after holonomic elimination."""
    system: str
    q: tuple
    u: tuple
    T: sp.Expr
    V: sp.Expr
    Q: sp.Matrix
    names: tuple
    kinds: tuple
    A: sp.Matrix
    b: sp.Matrix
    holonomic: dict
    eliminated: dict
    parameters: tuple
    parameter_values: dict
    elements: tuple = ()          # body-form mass elements in the coordinates q (nhstudy.input.bodies)
    T_written: sp.Expr | None = None   # the part of T written out by hand (None: all of T)
    charts: dict = field(default_factory=dict)   # label -> 0 where a frame's angles degenerate

    @property
    def L(self):
        return self.T - self.V

    @property
    def L_written(self):
        """The Lagrangian without the mass elements' kinetic energy (their inertia terms come from
        nhstudy.derive.kane): all of L for a hand-written system."""
        return (self.T if self.T_written is None else self.T_written) - self.V

    def bias(self) -> sp.Matrix:
        """d/dt(A u + b) without the A u' term."""
        rows = [time_derivative((self.A[i, :] * sp.Matrix(self.u))[0, 0] + self.b[i], self.q, self.u)
                for i in range(self.A.rows)]
        return sp.Matrix(rows) if rows else sp.zeros(0, 1)


_REDUCED = {}   # id(model) -> (model, Reduced): derive() and classify_constraints() share one reduction


def reduce_model(model) -> Reduced:
    hit = _REDUCED.get(id(model))
    if hit is not None and hit[0] is model:
        return hit[1]
    red = _reduce_model(model)
    if len(_REDUCED) >= 16:
        _REDUCED.pop(next(iter(_REDUCED)))
    _REDUCED[id(model)] = (model, red)
    return red


def _work_on(label):
    """Name the current step for a time limit's message (replaces the previous one of this function)."""
    from ..input.budget import _work
    if _work and _work[-1].startswith(_STEP):
        _work.pop()
    if label:
        _work.append(_STEP + label)


_STEP = "deriving "


def _reduce_model(model) -> Reduced:
    """Eliminate the holonomic constraints that say ``eliminate`` and express everything else in the
    remaining coordinates: energies, forces (by the chain rule), the other constraints."""
    t = TIME
    free = model.free_coordinates
    q = tuple(sym(c) for c in free)
    u = tuple(vel(c) for c in free)
    elim = model.eliminated
    subs = elimination_subs(elim, q, u)

    def sub(e):
        return sp.sympify(e).xreplace(subs)

    def expanded(e):
        e = sub(e)
        if not _nodes_exceed(e, 600) and sp.count_ops(e) < 300 and _affordable(e):
            calc = Calculus(e.free_symbols)
            e = calc.back(calc.expand(calc.to(e)))
        return tidy(e)

    with working_on("substituting the eliminated coordinates into the kinetic energy and multiplying it out"):
        T = expanded(model.kinetic)
        T_written = expanded(model.hand_kinetic) if model.elements else None
        elements = tuple(el.substituted(subs) for el in model.elements)
    with working_on("substituting the eliminated coordinates into the potential energy"):
        V = tidy(sub(model.potential))

    # generalized forces: Q_j = sum_i Q_i d(q_i)/d(q_j) over all declared coordinates
    Q = []
    for qj in q:
        total = sp.Integer(0)
        for cname, force in model.forces.items():
            if cname in elim:
                total += sub(force) * sp.diff(elim[cname], qj)
            elif sym(cname) == qj:
                total += sub(force)
        Q.append(tidy(total))

    names, kinds, rows, affine = [], [], [], []
    for c in model.nonholonomic:
        _work_on(f"the rows of the nonholonomic constraint {c.name}")
        e = sub(c.expr)
        if _nodes_exceed(e, 300):      # a generated rolling row: differentiated in symengine
            rowcalc = Calculus(e.free_symbols | set(u))
            es = rowcalc.to(e)
            row = [tidy(rowcalc.back(rowcalc.diff(es, ui))) for ui in u]
        else:
            row = [tidy(sp.diff(e, ui)) for ui in u]
        rest = tidy(e.xreplace({ui: 0 for ui in u}))      # affine in u (validated): the part without u
        names.append(c.name)
        kinds.append("nonholonomic")
        rows.append(row)
        affine.append(rest)
    holonomic = {}
    for h in model.holonomic:
        if h.eliminate:
            continue
        _work_on(f"the rows of the holonomic constraint {h.name}")
        phi = tidy(sub(h.expr))
        holonomic[h.name] = phi
        names.append(h.name)
        kinds.append("holonomic")
        rows.append([tidy(sp.diff(phi, qi)) for qi in q])
        affine.append(tidy(sp.diff(phi, t)))
    _work_on(None)
    n = len(q)
    A = sp.Matrix(rows) if rows else sp.zeros(0, n)
    b = sp.Matrix(affine) if affine else sp.zeros(0, 1)
    return Reduced(system=model.name, q=q, u=u, T=T, V=V, Q=sp.Matrix(Q) if Q else sp.zeros(0, 1),
                   names=tuple(names), kinds=tuple(kinds), A=A, b=b, holonomic=holonomic,
                   eliminated=elim, parameters=tuple(p.symbol for p in model.parameters),
                   parameter_values=model.parameter_values, elements=elements, T_written=T_written,
                   charts={k: tidy(sub(e)) for k, e in getattr(model, "charts", {}).items()})


def bracket_applicability(red) -> str | None:
    """Why the bracket of seed 002 does not apply to the reduced system, or None (shared by the
    symbolic and the numeric bracket)."""
    if red.L.has(TIME):
        return ("the Lagrangian depends on time explicitly; the bracket formulation needs a "
                "time-independent symplectic form")
    if any(bi != 0 for bi in red.b):
        bad = [red.names[i] for i in range(len(red.b)) if red.b[i] != 0]
        return (f"affine (time- or position-dependent offset) constraint(s) {', '.join(bad)}: "
                f"the bracket of seed 002 §2.5 is for linear constraints A(q) u = 0")
    return None
