"""``branch:``: the part of a family of (relative) equilibria a claim is about, by a sign condition.

    branch: "dot(x) > 0"                   the points where dot(x) > 0 (two expressions compared
                                           with >, <, >= or <=; any names a claim may use)
    branch: ["dot(x) > 0", "sigma17 < 3"]  several conditions, all of them
    branch: {dot(x): positive}             the same as a mapping, expression: positive |
                                           negative | nonnegative | nonpositive

A family can have several branches: continuation records the branch it starts on (``branch: 0``
in the equilibria record) and the branch that turns back at a fold (``branch: 1``), and a
symmetric system often has a mirror family (dot(x) < 0 for dot(x) > 0). A claim about a family
(``value``, ``stability``, ``eigenvalues``) that names a branch is decided on the points where the
condition holds, and is also checked on the rest of the family; one that names none is decided on
every point, and checked on each continuation branch too. The record's ``branches`` list has a
verdict per branch, so a statement true on the branch a paper assumes is not refuted by its mirror.
"""
from __future__ import annotations

import ast
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..input.expr import sym

__all__ = ["Condition", "Branch", "Continuation", "parse_branch", "parts", "describe_continuation", "SIGNS"]

OPS = {ast.Gt: ">", ast.Lt: "<", ast.GtE: ">=", ast.LtE: "<="}
SIGNS = {"positive": ">", "negative": "<", "nonnegative": ">=", "nonpositive": "<="}
NEGATE = {">": "<=", "<": ">=", ">=": "<", "<=": ">"}
EXAMPLE = "'dot(x) > 0', a list of such conditions, or a mapping such as {dot(x): positive}"


@dataclass(frozen=True)
class Condition:
    expr: sp.Expr        # lhs - rhs
    op: str              # > < >= <=
    text: str

    def holds(self, value: float) -> bool:
        return {">": value > 0, "<": value < 0, ">=": value >= 0, "<=": value <= 0}[self.op]


@dataclass(frozen=True)
class Branch:
    """The points where every condition holds (``negated``: where some condition fails)."""
    conditions: tuple
    negated: bool = False

    @property
    def label(self) -> str:
        if not self.negated:
            return " and ".join(c.text for c in self.conditions)
        if len(self.conditions) == 1:
            c = self.conditions[0]
            return c.text.replace(f" {c.op} ", f" {NEGATE[c.op]} ", 1) if f" {c.op} " in c.text else f"not ({c.text})"
        return "not (" + " and ".join(c.text for c in self.conditions) + ")"

    def complement(self) -> "Branch":
        return Branch(self.conditions, not self.negated)

    def selects(self, env, point) -> bool:
        ok = all(c.holds(_value(env, c.expr, point["state"])) for c in self.conditions)
        return ok != self.negated


@dataclass(frozen=True)
class Continuation:
    """One branch of the equilibria record (0: from the start value; 1: past a fold)."""
    index: int
    text: str = ""

    @property
    def label(self) -> str:
        return f"continuation branch {self.index}" + (f" ({self.text})" if self.text else "")

    def selects(self, env, point) -> bool:
        return int(point.get("branch", 0) or 0) == self.index


def _value(env, expr, state) -> float:
    subs = dict(env.values)
    subs.update({sym(k): sp.Float(v) for k, v in state.items() if v is not None})
    v = sp.sympify(env.expand(expr)).xreplace(subs).evalf()
    try:
        c = complex(v)
    except TypeError:
        return float("nan")
    return c.real if abs(c.imag) < 1e-12 else float("nan")


def _condition(ck, text, path, container, key):
    if not isinstance(text, str):
        ck.P.add(path, f"found {text!r}; expected a sign condition such as {EXAMPLE}", container, key)
        return None
    try:
        tree = ast.parse(text.strip(), mode="eval").body
    except SyntaxError:
        tree = None
    if not isinstance(tree, ast.Compare) or len(tree.ops) != 1 or type(tree.ops[0]) not in OPS:
        ck.P.add(path, f"found {text!r}; expected one comparison of two expressions with >, <, >= or <=, "
                       f"such as 'dot(x) > 0'", container, key)
        return None
    left = ck.expr("branch", text=ast.unparse(tree.left), path=path, container=container, ckey=key)
    right = ck.expr("branch", text=ast.unparse(tree.comparators[0]), path=path, container=container, ckey=key)
    if left is None or right is None:
        return None
    return Condition(left - right, OPS[type(tree.ops[0])], " ".join(text.split()))


def parse_branch(ck):
    """The claim's ``branch`` (a Branch) or None; problems go to ck.P, located."""
    raw = ck.item.get("branch")
    if raw is None:
        return None
    where = f"{ck.where}.branch"
    conds = []
    if isinstance(raw, str):
        conds.append(_condition(ck, raw, where, ck.item, "branch"))
    elif isinstance(raw, list) and raw:
        conds += [_condition(ck, t, f"{where}[{i}]", raw, i) for i, t in enumerate(raw)]
    elif isinstance(raw, dict) and raw:
        for k, v in raw.items():
            if v not in SIGNS:
                from ..core.errors import did_you_mean
                ck.P.add(f"{where}.{k}", f"found {v!r}; expected one of {', '.join(SIGNS)}"
                         + did_you_mean(str(v), SIGNS), raw, k)
                conds.append(None)
                continue
            e = ck.expr("branch", text=str(k), path=f"{where}.{k}", container=raw, ckey=k)
            conds.append(None if e is None else Condition(e, SIGNS[v], f"{k} {SIGNS[v]} 0"))
    else:
        ck.add("branch", f"found {raw!r}; expected a sign condition: {EXAMPLE}")
        return None
    if any(c is None for c in conds):
        return None
    return Branch(tuple(conds))


def describe_continuation(record: dict, index: int) -> str:
    """Where a continuation branch lies, in words: from the start or past a fold, and the state
    variables whose sign is the same at all its points and the opposite on the other branches."""
    ok = [p for p in record.get("points", []) if p.get("status") == "ok" and isinstance(p.get("state"), dict)]
    mine = [p for p in ok if int(p.get("branch", 0) or 0) == index]
    others = [p for p in ok if int(p.get("branch", 0) or 0) != index]
    words = []
    if index == 0:
        words.append("from the start value")
    else:
        folds = [e for e in record.get("ends", []) if e.get("kind") == "fold"]
        if folds:
            words.append(f"past the fold at {folds[0]['at']:.6g}")
    signs = []
    if mine and others:
        for name in mine[0]["state"]:
            a = np.array([p["state"].get(name) for p in mine], dtype=float)
            b = np.array([p["state"].get(name) for p in others], dtype=float)
            if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
                continue
            if np.all(a > 0) and np.all(b < 0):
                signs.append(f"{name} > 0")
            elif np.all(a < 0) and np.all(b > 0):
                signs.append(f"{name} < 0")
    return "; ".join(words + signs[:2])


def parts(branch, record) -> list:
    """The branches a claim about ``record`` is reported on: the named one and the rest of the
    family, or each continuation branch when none is named (empty: nothing to split)."""
    if not isinstance(record, dict):
        return []
    if branch is not None:
        return [branch, branch.complement()]
    found = sorted({int(p.get("branch", 0) or 0) for p in record.get("points", []) if p.get("status") == "ok"})
    if len(found) < 2:
        return []
    return [Continuation(b, describe_continuation(record, b)) for b in found]
