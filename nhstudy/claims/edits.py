"""How far a repaired reading is from the printed claim: one small edit, or more.

A typo repair (a claim's ``reading:``) is accepted only when it is small, measured on the parsed
expressions (sympy's canonical form of nhstudy.input.expr, so spacing, parentheses and the order of
terms or factors do not count):

    sign     one subexpression negated: a term, a factor or the whole (a + b -> a - b, -x -> x)
    factor   one subexpression multiplied by a number or a name or their reciprocal (x -> 4*x,
             x/2 -> x, R*x -> x), or one number changed (-1/(M*R**2) -> -4/(M*R**2)); the numbers
             are small fractions (numerator and denominator at most 64): a measured value such as
             0.3142 -> 0.7549 is another result, not a misprinted factor
    symbol   one name replaced by another, at one place or everywhere (an index lambda_1 ->
             lambda_3, a lost dot f -> dot(f), a letter g -> G)

A claim made of several expressions (the entries of a matrix or vector, the two functions of a
bracket) may change several of them, by the same edit: the same kind and the same new name or
number (one index of a formula the claim writes out for k = 1, 2). Anything else is more than one
edit. The edit is located by walking both trees together down to the one place where they differ,
then tried there (and, if the canonical form moved things, at every place below it).
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..input.expr import to_text

__all__ = ["Edit", "one_edit", "spec_edits", "describe", "MAX_SEARCH_NODES"]

MAX_SEARCH_NODES = 400      # the subtree searched place by place when the walk cannot locate the edit
MAX_OPS_CHANGE = 6          # an edit adds or removes at most this many operations
MAX_TERM = 64               # a factor or a changed number is p/q with |p|, q at most this


@dataclass(frozen=True)
class Edit:
    kind: str          # "sign" | "factor" | "number" | "symbol"
    old: str           # the printed piece
    new: str           # the repaired piece
    token: str = ""    # what must agree for two entries to count as the same edit (the new name, the factor)
    where: str = ""    # the claim key (and entry) it is in

    @property
    def same_as(self):
        return (self.kind, self.token)

    def words(self) -> str:
        what = {"sign": "one sign", "factor": "one factor", "number": "one number", "symbol": "one symbol"}[self.kind]
        return f"{what}: {self.old} -> {self.new}"


def _txt(e) -> str:
    try:
        return to_text(e)
    except Exception:  # noqa: BLE001 - a piece that cannot be printed is still an edit
        return str(e)


def _replace(expr, path, new):
    if not path:
        return new
    args = list(expr.args)
    args[path[0]] = _replace(args[path[0]], path[1:], new)
    return expr.func(*args)


def _at(expr, path):
    for i in path:
        expr = expr.args[i]
    return expr


def _nodes(expr, path=()):
    yield path, expr
    for i, a in enumerate(expr.args):
        yield from _nodes(a, path + (i,))


def _focus(p, q, path=()):
    """The path in p of the one place where p and q differ (walking both trees while they agree
    everywhere but in one argument; the terms of a sum and the factors of a product in any order),
    the subtree of p there and that of q."""
    while p.func == q.func and p.args and q.args:
        if p.func in (sp.Add, sp.Mul):
            rest_q = list(q.args)
            unmatched = []
            for i, a in enumerate(p.args):
                if a in rest_q:
                    rest_q.remove(a)
                else:
                    unmatched.append(i)
            if len(unmatched) != 1 or len(rest_q) != 1:
                break
            i, q_next = unmatched[0], rest_q[0]
        elif len(p.args) == len(q.args):
            diff = [i for i, (a, b) in enumerate(zip(p.args, q.args)) if a != b]
            if len(diff) != 1:
                break
            i, q_next = diff[0], q.args[diff[0]]
        else:
            break
        p, q, path = p.args[i], q_next, path + (i,)
    return path, p, q


def _simple(n) -> bool:
    """A number a misprint can change: a small fraction (not a measured value)."""
    return isinstance(n, sp.Rational) and abs(n.p) <= MAX_TERM and n.q <= MAX_TERM


def _candidates(sub, p_all, q_all):
    """(kind, replacement, token) edits of the subtree ``sub`` to try."""
    yield "sign", -sub, ""
    numbers = {n for n in (p_all.atoms(sp.Number) | q_all.atoms(sp.Number)) if n not in (0, 1, -1) and _simple(n)}
    names = p_all.free_symbols | q_all.free_symbols
    if isinstance(sub, sp.Number) and _simple(sub):
        for n in q_all.atoms(sp.Number):
            if n != sub and _simple(n):
                yield "number", n, _txt(n)
    if isinstance(sub, sp.Symbol):
        for s in sorted(names, key=lambda s: s.name):
            if s != sub:
                yield "symbol", s, s.name
    for k in sorted(numbers | {abs(n) for n in numbers}, key=lambda n: float(n)):
        if k > 0:
            for f in {k, 1 / k}:
                yield "factor", f * sub, _txt(f)
    for s in sorted(names, key=lambda s: s.name):
        yield "factor", s * sub, s.name
        yield "factor", sub / s, f"1/{s.name}"


def one_edit(printed, repaired) -> Edit | None:
    """The one small edit that turns ``printed`` into ``repaired`` (sympy expressions), or None."""
    p, q = sp.sympify(printed), sp.sympify(repaired)
    if p == q:
        return None
    try:
        if abs(int(sp.count_ops(p)) - int(sp.count_ops(q))) > MAX_OPS_CHANGE:
            return None
    except (TypeError, ValueError):      # pragma: no cover - count_ops works on parsed expressions
        return None
    sp_only, sq_only = p.free_symbols - q.free_symbols, q.free_symbols - p.free_symbols
    if len(sp_only) > 1 or len(sq_only) > 1:
        return None
    # a name replaced everywhere
    for a in sp_only:
        for b in sq_only:
            if p.xreplace({a: b}) == q:
                return Edit("symbol", a.name, b.name, b.name)
    path, sub, target = _focus(p, q)
    for kind, new, token in _candidates(sub, p, q):
        if _replace(p, path, new) == q:
            return Edit(kind, _txt(sub), _txt(new), token)
    # the canonical form may have moved things: every place below the focus
    nodes = list(_nodes(sub, path))
    if len(nodes) > MAX_SEARCH_NODES:
        return None
    for where, node in nodes[1:]:
        for kind, new, token in _candidates(node, p, q):
            if _replace(p, where, new) == q:
                return Edit(kind, _txt(node), _txt(new), token)
    return None


# -- whole claims: the parsed spec of the printed claim against that of a reading ---------------
_LABELS = {"value": "equals", "rhs": "equals", "lhs": None, "f": None, "S": None, "q": None, "H": "hamiltonian"}


def _label(path, key):
    head = path[0] if path else ""
    name = _LABELS.get(head, head) if head in _LABELS else head
    if name is None:
        name = key
    rest = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in path[1:])
    return f"{name}{rest}"


def _walk(a, b, path, key, out, other):
    if isinstance(a, sp.MatrixBase) or isinstance(b, sp.MatrixBase):
        if not (isinstance(a, sp.MatrixBase) and isinstance(b, sp.MatrixBase)) or a.shape != b.shape:
            other.append(f"{_label(path, key)} has another shape")
            return
        for i in range(a.rows):
            for j in range(a.cols):
                _walk(a[i, j], b[i, j], path + (i, j), key, out, other)
        return
    if isinstance(a, sp.Basic) or isinstance(b, sp.Basic):
        if isinstance(a, sp.Basic) and isinstance(b, sp.Basic):
            if a != b:
                out.append((_label(path, key), a, b))
        else:
            other.append(_label(path, key))
        return
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) != set(b):
            other.append(f"{_label(path, key)} has other entries ({', '.join(sorted(map(str, set(a) ^ set(b))))})")
            return
        for k in a:
            _walk(a[k], b[k], path + (k,), key, out, other)
        return
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        if len(a) != len(b):
            other.append(f"{_label(path, key)} has another length")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            _walk(x, y, path + (i,), key, out, other)
        return
    if a != b:
        other.append(_label(path, key))


def spec_edits(printed: dict, reading: dict, key: str):
    """(changed expressions [(label, printed, repaired)], other differences [label]) between two
    parsed specs of one claim kind (``key``: the kind's own key, for labels)."""
    out, other = [], []
    for k in sorted(set(printed) | set(reading), key=str):
        _walk(printed.get(k), reading.get(k), (k,), key, out, other)
    return out, other


def describe(printed: dict, reading: dict, key: str):
    """(the edit, or None, and why not): the reading as one small edit of the printed claim."""
    changed, other = spec_edits(printed, reading, key)
    if other:
        return None, (f"it changes {', '.join(other)}, which is not an expression of the claim; a reading "
                      f"changes expressions only")
    if not changed:
        return None, "it does not change the claim (the repaired expressions equal the printed ones)"
    edits = []
    for label, a, b in changed:
        e = one_edit(a, b)
        if e is None:
            return None, (f"{label} differs from the printed {_txt(a)[:80]!r} by more than one sign, factor, "
                          f"number or symbol (repaired: {_txt(b)[:80]!r})")
        edits.append(Edit(e.kind, e.old, e.new, e.token, label))
    kinds = {e.same_as for e in edits}
    if len(kinds) > 1:
        return None, ("it makes different edits in " + ", ".join(f"{e.where} ({e.words()})" for e in edits)
                      + "; a repair is one edit (the same one in every entry it changes)")
    first = edits[0]
    if len(edits) == 1:
        return Edit(first.kind, first.old, first.new, first.token, first.where), ""
    olds = ", ".join(dict.fromkeys(e.old for e in edits))
    return Edit(first.kind, olds, first.new, first.token, ", ".join(e.where for e in edits)), ""
