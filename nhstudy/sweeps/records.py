"""Outcomes recorded from a simulated motion: a small language over trajectories.

    final(EXPR)        the value of EXPR at the end of the run
    initial(EXPR)      ... at the start
    first_zero(EXPR)   the time of its first sign change (nan when it keeps its sign)
    max(EXPR), min(EXPR), mean(EXPR)
    + - * / **, numbers, parentheses, and one comparison (< <= > >=) giving true or false

EXPR is an expression of the state in nhstudy's expression language (parsed by nhstudy.input.expr.parse:
nothing is executed); the outer language is walked through its own allow-list the same way.
"""
from __future__ import annotations

import ast
import math
from dataclasses import dataclass

import numpy as np

from ..claims.trajectory import first_sign_change
from ..input.expr import ExprError, parse

__all__ = ["Record", "parse_record", "FUNCTIONS"]

FUNCTIONS = ("final", "initial", "first_zero", "max", "min", "mean")
_OPS = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b, ast.Mult: lambda a, b: a * b,
        ast.Div: lambda a, b: a / b if b != 0 else math.nan, ast.Pow: lambda a, b: a ** b}
_CMP = {ast.Lt: lambda a, b: a < b, ast.LtE: lambda a, b: a <= b, ast.Gt: lambda a, b: a > b,
        ast.GtE: lambda a, b: a >= b}
MAX_LENGTH = 2000


@dataclass(frozen=True)
class Record:
    text: str
    tree: object                  # the checked ast
    exprs: tuple                  # the state expressions inside the trajectory functions, in order
    boolean: bool                 # a comparison: the outcome is true or false

    def evaluate(self, t, values_of) -> float | bool:
        """The outcome on one trajectory: ``values_of(expr)`` gives the array of an expression's
        values at the samples ``t``."""
        cache = {}

        def series(e):
            if e not in cache:
                cache[e] = np.asarray(values_of(e), dtype=float)
            return cache[e]
        return _eval(self.tree.body, t, series, self)


def _eval(node, t, series, rec):
    if isinstance(node, ast.Constant):
        return float(node.value)
    if isinstance(node, ast.UnaryOp):
        v = _eval(node.operand, t, series, rec)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp):
        a, b = _eval(node.left, t, series, rec), _eval(node.right, t, series, rec)
        try:
            return float(_OPS[type(node.op)](a, b))
        except (OverflowError, ZeroDivisionError, ValueError):
            return math.nan
    if isinstance(node, ast.Compare):
        a, b = _eval(node.left, t, series, rec), _eval(node.comparators[0], t, series, rec)
        return bool(_CMP[type(node.ops[0])](a, b)) if a == a and b == b else False
    if isinstance(node, ast.Call):
        name = node.func.id
        v = series(rec.exprs[node._nhs_index])
        if v.size == 0:
            return math.nan
        if name == "final":
            return float(v[-1])
        if name == "initial":
            return float(v[0])
        if name == "first_zero":
            t0, _ = first_sign_change(t, v)
            return math.nan if t0 is None else float(t0)
        return float({"max": np.max, "min": np.min, "mean": np.mean}[name](v))
    raise ValueError(f"not an outcome expression: {ast.dump(node)[:60]}")   # pragma: no cover - parse refuses it


def parse_record(text) -> Record:
    """A checked outcome expression, or ExprError saying what is wrong."""
    if not isinstance(text, str) or not text.strip():
        raise ExprError(f"found {text!r}; expected an outcome such as \"final(dot(x)) * initial(dot(x)) < 0\"")
    if len(text) > MAX_LENGTH:
        raise ExprError(f"an outcome of {len(text)} characters is longer than the limit of {MAX_LENGTH}")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ExprError(f"syntax error at column {exc.offset or 0}: {exc.msg}") from None
    exprs = []
    source = text.strip()

    def check(node, top):
        if isinstance(node, ast.Compare):
            if not top or len(node.ops) != 1 or type(node.ops[0]) not in _CMP:
                raise ExprError("one comparison (<, <=, > or >=) at the outside of an outcome is allowed")
            check(node.left, False)
            check(node.comparators[0], False)
            return
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise ExprError(f"found {node.value!r}; numbers only")
            return
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            check(node.operand, False)
            return
        if isinstance(node, ast.BinOp) and type(node.op) in _OPS:
            check(node.left, False)
            check(node.right, False)
            return
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in FUNCTIONS:
            if len(node.args) != 1 or node.keywords:
                raise ExprError(f"{node.func.id}() takes one expression of the state")
            inner = ast.get_source_segment(source, node.args[0])
            try:
                e = parse(inner)
            except ExprError as exc:
                raise ExprError(f"in {node.func.id}({inner}): {exc}") from None
            node._nhs_index = len(exprs)
            exprs.append(e)
            return
        if isinstance(node, ast.Name):
            raise ExprError(f"'{node.id}' must sit inside one of {', '.join(FUNCTIONS)}, e.g. final({node.id})")
        raise ExprError(f"'{ast.unparse(node)[:40]}' is not allowed in an outcome; use {', '.join(FUNCTIONS)}, "
                        f"numbers, + - * / ** and one comparison")
    check(tree.body, True)
    return Record(text=source, tree=tree, exprs=tuple(exprs), boolean=isinstance(tree.body, ast.Compare))
