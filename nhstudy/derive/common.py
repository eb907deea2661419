"""From a Model to the reduced symbolic pieces every formulation starts from."""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache

import sympy as sp

from ..input.expr import TIME, sym, vel
from ..input.budget import fast_ops, working_on  # noqa: F401 (fast_ops: the derivation's size gate)
from ..input.calculus import (Calculus, _nodes_exceed, elimination_subs, parameter_subs,  # noqa: F401
                             time_derivative)

__all__ = ["Reduced", "reduce_model", "tidy", "time_derivative", "elimination_subs", "parameter_subs", "Calculus",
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


def _monomial_sum(expr) -> bool:
    """Whether ``expr`` is a sum of monomials: each term a rational number times powers (positive
    integer exponents) of symbols and of sin/cos of a symbol, as the expanded entries of a mass matrix
    are. For these ``_factor_terms`` gives sympy's factor_terms without its Factors objects."""
    if not expr.is_Add:
        return False
    for term in expr.args:
        for factor in sp.Mul.make_args(term):
            if factor.is_Rational:
                continue
            base = factor
            if factor.is_Pow:
                if not (factor.exp.is_Integer and factor.exp > 0):
                    return False
                base = factor.base
            if not (base.is_Symbol or (isinstance(base, (sp.sin, sp.cos)) and base.args[0].is_Symbol)):
                return False
    return True


def _polynomial(expr) -> bool:
    """Whether ``expr`` is a polynomial with rational coefficients in symbols and in sin/cos of a
    symbol (sums, products, positive integer powers; no floats): multiplied out, it is the same sum of
    monomials whoever expands it, and sympy's Add and Mul put it in the one canonical order."""
    stack = [expr]
    while stack:
        e = stack.pop()
        if e.is_Symbol or e.is_Rational:
            continue
        if e.is_Add or e.is_Mul:
            stack.extend(e.args)
        elif e.is_Pow and e.exp.is_Integer and e.exp > 0:
            stack.append(e.base)
        elif not (isinstance(e, (sp.sin, sp.cos)) and e.args[0].is_Symbol):
            return False
    return True


def _expand(expr):
    """``sp.expand(expr)``; a polynomial (``_polynomial``) is multiplied out by symengine and converted
    back, the same expression in less than half the time (tests/derive/test_derive_speed.py)."""
    if not _polynomial(expr):
        return sp.expand(expr)
    symbols = expr.free_symbols
    if len({s.name for s in symbols}) != len(symbols):   # pragma: no cover - two symbols of one name
        return sp.expand(expr)
    calc = Calculus(symbols)
    if calc.se is None:  # pragma: no cover
        return sp.expand(expr)
    return calc.back(calc.expand(calc.to(expr)))


def _factor_terms(expr):
    """``sp.factor_terms(expr)``, exactly, for a sum of monomials (``_monomial_sum``); any other
    expression goes to sympy. sympy's gcd_terms builds a Factors object per term and per quotient, and
    each compares its dict with 1 by sympifying it into a sorted Dict: half of tidying the 20-link
    pendulum's mass matrix. The same steps here on plain dicts: the content (a positive rational)
    and a common sign out first (factor_terms), then the gcd of the terms (the gcd of the
    coefficients, the least power of each common base) divided out (gcd_terms with isprimitive,
    clear and fraction False, factor_terms' flags), the results put together by sympy's own
    _keep_coeff as there. tests/derive/test_derive_speed.py compares it with sympy's on random sums."""
    from sympy.core.mul import _keep_coeff
    if not _monomial_sum(expr):
        return sp.factor_terms(expr)
    cont, p = expr.as_content_primitive(radical=False, clear=False)
    if not p.is_Add or not _monomial_sum(p):       # pragma: no cover - content of a sum of monomials
        return sp.factor_terms(expr)
    terms = list(p.args)          # factor_terms' do() leaves each monomial as it is
    if not any(t.as_coeff_Mul()[0].extract_multiplicatively(-1) is None for t in terms):
        cont, terms = -cont, [-t for t in terms]
    parsed = []
    for t in terms:
        coeff, factors = t.as_coeff_mul()
        powers = {}
        for f in factors:
            base, e = (f.base, int(f.exp)) if f.is_Pow else (f, 1)
            powers[base] = powers.get(base, 0) + e
        parsed.append((coeff, powers))
    g_coeff = parsed[0][0]
    g_powers = dict(parsed[0][1])
    for coeff, powers in parsed[1:]:
        g_coeff = g_coeff.gcd(coeff)
        g_powers = {b: min(e, powers[b]) for b, e in g_powers.items() if b in powers}
    inverse = 1 / g_coeff
    numers = []
    for coeff, powers in parsed:
        rest = [b ** (e - g_powers.get(b, 0)) if e - g_powers.get(b, 0) != 1 else b
                for b, e in powers.items() if e - g_powers.get(b, 0)]
        numers.append((coeff * inverse) * sp.Mul(*rest))
    g = g_coeff * sp.Mul(*[b ** e if e != 1 else b for b, e in g_powers.items()])
    numer = sp.Add(*numers)
    coeff, factors = g.as_coeff_Mul()
    c, _coeff = coeff.as_coeff_Mul()
    if not c.is_Integer and numer.is_Add:
        n, d = c.as_numer_denom()
        _numer = numer / d
        if any(a.as_coeff_Mul()[0].is_Integer for a in _numer.args):
            numer = _numer
            coeff = n * _coeff
    return _keep_coeff(cont, _keep_coeff(coeff, factors * numer, clear=False), clear=False, sign=True)


def tidy(expr, limit: int = 400):
    """A readable, exactly equal form, cheaply: the smallest of the expression itself, its expansion
    with sin^2 = 1 - cos^2 applied, and (for rational functions) the cancelled form of that.

    ``sp.simplify`` (trigsimp in particular) took tens of seconds on the bundled systems and is not
    used; expressions above ``limit`` operations are returned as they are."""
    expr = sp.sympify(expr)
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(cache(lambda e: tidy(e, limit)))     # equal entries tidied once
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
            expanded = _expand(expr)
            add(expanded)
            for f, g in ((sp.sin, sp.cos), (sp.cos, sp.sin)):
                if expanded.has(f):
                    reduced = _reduce_trig_squares(expanded, f, g)
                    if reduced is not expanded:   # no f**2 in it: expanding it again gives `expanded`
                        add(_expand(reduced))
    except (RecursionError, NotImplementedError, sp.PolynomialError):  # pragma: no cover
        pass
    size, best = min(sized, key=lambda c: c[0])     # the first of the smallest, the input on a tie
    if best is not expr:
        factored = _factor_terms(best)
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
