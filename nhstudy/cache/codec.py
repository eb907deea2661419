"""Plain data and sympy expressions as JSON, and back: what the cache stores instead of pickles.

``encode(value) -> (doc, table)`` and ``decode(doc, table) -> value``. Nothing in an entry is code:

* scalars (None, bool, int, float, str) are themselves; containers are one-key objects:
  ``{"l": [...]}`` list, ``{"t": [...]}`` tuple, ``{"d": {...}}`` dict with string keys,
  ``{"k": [[key, value], ...]}`` other dicts, ``{"s": [...]}`` set, ``{"c": [re, im]}`` complex,
  ``{"n": [dtype, value]}`` numpy scalar, ``{"a": [dtype, shape, values]}`` numpy array,
  ``{"m": [rows, cols, [expressions]]}`` sympy Matrix, ``{"x": i}`` the i-th expression;
* expressions are a table of nodes, each a list ``[op, ...]`` whose children are indices of
  earlier nodes (so decoding is a loop, never a recursion, and shared subexpressions are stored
  and rebuilt once): ``["s", name]`` a real symbol, ``["i", "123"]`` an integer, ``["q", p, q]`` a
  rational, ``["f", sign, mantissa (hex), exponent, bits, precision]`` a Float, ``["pi"]``, ``["e"]``,
  ``["+", children]``, ``["*", children]``, ``["^", base, exponent]``, ``["F", name, children]`` a
  function of the expression language (``FUNCTIONS``).

Decoding builds each node exactly as it was (same arguments in the same order, so the result is
``==`` to what was stored: sympy's text form does not round-trip exactly, and parsing it back took
longer than deriving the bicycle); every op, name and index is checked against an allow-list, and
anything else is :class:`CodecError`. An expression with any other kind of node, or a value of any
other type, cannot be stored (:class:`Unstorable`): the caller then does not cache it.
"""
from __future__ import annotations

import math
import re

import numpy as np
import sympy as sp

from ..input.expr import FUNCTIONS, sym

__all__ = ["encode", "decode", "CodecError", "Unstorable", "MAX_NODES", "DECODE_ERRORS"]

MAX_NODES = 5_000_000
MAX_INT_CHARS = 400
NAME_RE = re.compile(r"^(?:[A-Za-z_][A-Za-z0-9_]*|dot\([A-Za-z_][A-Za-z0-9_]*\))$")
_FUNCTION_CLASSES = {cls: name for name, cls in FUNCTIONS.items() if isinstance(cls, type)}
_FUNCTION_CLASSES.update({sp.Abs: "Abs", sp.sign: "sign", sp.exp: "exp", sp.log: "log", sp.atan2: "atan2"})
_BY_NAME = {name: cls for cls, name in _FUNCTION_CLASSES.items()}
_ARITY = {"atan2": 2}
_DTYPES = ("float64", "int64", "complex128", "bool")


class CodecError(ValueError):
    """A cache document that is not well-formed data of this codec."""


class Unstorable(TypeError):
    """A value the codec does not store (a node or type outside the allow-list)."""


# what decoding a damaged entry may raise, beyond CodecError: the entry is then ignored (a miss)
DECODE_ERRORS = (CodecError, ValueError, OverflowError, TypeError, KeyError, IndexError, AttributeError,
                 RecursionError, MemoryError)


class _Table:
    def __init__(self):
        self.nodes = []
        self.index = {}

    def add(self, expr) -> int:
        """Index of ``expr``, adding it and its subexpressions (iteratively, children first)."""
        expr = sp.sympify(expr)
        if expr in self.index:
            return self.index[expr]
        stack = [(expr, False)]
        while stack:
            e, ready = stack.pop()
            if e in self.index:
                continue
            children = _children(e)
            if not ready and any(c not in self.index for c in children):
                stack.append((e, True))
                stack.extend((c, False) for c in children if c not in self.index)
                continue
            self.index[e] = len(self.nodes)
            self.nodes.append(_node(e, [self.index[c] for c in children]))
        return self.index[expr]


def _children(e):
    if e.is_Atom:
        return ()
    return e.args


def _node(e, kids):
    if e.is_Symbol:
        if not isinstance(e, sp.Symbol) or isinstance(e, sp.Dummy) or e != sym(e.name) or not NAME_RE.match(e.name):
            raise Unstorable(f"the symbol {e.name!r} is not a plain real symbol")
        return ["s", e.name]
    if e.is_Integer:
        return ["i", str(int(e))]
    if e.is_Rational:
        return ["q", str(int(e.p)), str(int(e.q))]
    if e.is_Float:
        sign, man, exp, bc = e._mpf_
        return ["f", int(sign), format(int(man), "x"), int(exp), int(bc), int(e._prec)]
    if e is sp.pi:
        return ["pi"]
    if e is sp.E:
        return ["e"]
    if e.is_Add:
        return ["+", kids]
    if e.is_Mul:
        return ["*", kids]
    if e.is_Pow:
        return ["^", kids[0], kids[1]]
    name = _FUNCTION_CLASSES.get(type(e))
    if name is not None:
        return ["F", name, kids]
    raise Unstorable(f"{type(e).__name__} is not an expression the cache stores")


def encode(value):
    """(doc, table): ``value`` as JSON-able data and the expression table it refers to."""
    table = _Table()
    return _encode(value, table, 0), table.nodes


def _encode(v, table, depth):
    if depth > 64:
        raise Unstorable("nested deeper than 64 levels")
    if v is None or isinstance(v, (bool, str)):
        return v
    if isinstance(v, int) and not isinstance(v, np.integer):
        if len(str(v)) > MAX_INT_CHARS:
            raise Unstorable("an integer too large to store")
        return v
    if isinstance(v, float) and not isinstance(v, np.floating):
        return v
    rec = lambda x: _encode(x, table, depth + 1)   # noqa: E731
    if isinstance(v, sp.MatrixBase):
        return {"m": [v.rows, v.cols, [table.add(e) for e in v]]}
    if isinstance(v, sp.Basic):
        return {"x": table.add(v)}
    if isinstance(v, np.ndarray):
        if v.dtype.name not in _DTYPES:
            raise Unstorable(f"a numpy array of {v.dtype}")
        flat = v.ravel().tolist()
        if v.dtype.name == "complex128":
            flat = [[z.real, z.imag] for z in flat]
        return {"a": [v.dtype.name, list(v.shape), flat]}
    if isinstance(v, np.generic):
        if v.dtype.name not in _DTYPES:
            raise Unstorable(f"a numpy {v.dtype}")
        item = v.item()
        return {"n": [v.dtype.name, [item.real, item.imag] if isinstance(item, complex) else item]}
    if isinstance(v, complex):
        return {"c": [v.real, v.imag]}
    if isinstance(v, list):
        return {"l": [rec(x) for x in v]}
    if isinstance(v, tuple):
        return {"t": [rec(x) for x in v]}
    if isinstance(v, (set, frozenset)):
        return {"s": [rec(x) for x in v]}
    if isinstance(v, dict):
        if all(isinstance(k, str) for k in v):
            return {"d": {k: rec(x) for k, x in v.items()}}
        return {"k": [[rec(k), rec(x)] for k, x in v.items()]}
    raise Unstorable(f"a {type(v).__name__} is not data the cache stores")


def decode(doc, nodes):
    """The value of ``doc``; ``nodes`` its expression table. CodecError if either is malformed."""
    exprs = _decode_table(nodes)
    return _decode(doc, exprs, 0)


def _int(text):
    if not isinstance(text, str) or not 0 < len(text) <= MAX_INT_CHARS or not re.fullmatch(r"-?[0-9]+", text):
        raise CodecError("an integer node is not a decimal string")
    return int(text)


def _kids(idx, n):
    if not isinstance(idx, list) or not all(isinstance(i, int) and not isinstance(i, bool) and 0 <= i < n
                                            for i in idx):
        raise CodecError("a node refers to a node that is not before it")
    return idx


def _decode_table(nodes):
    if not isinstance(nodes, list) or len(nodes) > MAX_NODES:
        raise CodecError("the expression table is not a list of at most MAX_NODES nodes")
    out = []
    for n, node in enumerate(nodes):
        if not isinstance(node, list) or not node or not isinstance(node[0], str):
            raise CodecError(f"node {n} is not [op, ...]")
        op, rest = node[0], node[1:]
        if op == "s" and len(rest) == 1 and isinstance(rest[0], str) and NAME_RE.match(rest[0]):
            e = sym(rest[0])
        elif op == "i" and len(rest) == 1:
            e = sp.Integer(_int(rest[0]))
        elif op == "q" and len(rest) == 2:
            p, q = _int(rest[0]), _int(rest[1])
            if q <= 0:
                raise CodecError("a rational with a denominator that is not positive")
            e = sp.Rational(p, q)
        elif op == "f" and len(rest) == 5 and all(isinstance(x, int) and not isinstance(x, bool)
                                                  for x in (rest[0], rest[2], rest[3], rest[4])) \
                and isinstance(rest[1], str) and re.fullmatch(r"[0-9a-f]{1,200}", rest[1]) \
                and rest[0] in (0, 1) and 0 < rest[4] <= 4096 and abs(rest[2]) < 10**6:
            e = sp.Float._new((rest[0], int(rest[1], 16), rest[2], rest[3]), rest[4])
        elif op == "pi" and not rest:
            e = sp.pi
        elif op == "e" and not rest:
            e = sp.E
        elif op in ("+", "*") and len(rest) == 1 and len(_kids(rest[0], n)) >= 2:
            args = tuple(out[i] for i in rest[0])
            e = (sp.Add if op == "+" else sp.Mul)._from_args(args)
        elif op == "^" and len(rest) == 2:
            b, x = _kids(list(rest), n)
            e = sp.Pow(out[b], out[x], evaluate=False)
        elif op == "F" and len(rest) == 2 and rest[0] in _BY_NAME \
                and len(_kids(rest[1], n)) == _ARITY.get(rest[0], 1):
            e = _BY_NAME[rest[0]](*(out[i] for i in rest[1]), evaluate=False)
        else:
            raise CodecError(f"node {n} ({op!r}) is not an expression node of the cache")
        out.append(e)
    return out


def _numeric(dtype: str, values: list):
    """``values`` (JSON numbers, or [re, im] pairs for complex128) as a numpy array of ``dtype``;
    CodecError for anything else (a value out of its type's range, a string, a nested list …)."""
    def scalar(v):
        return isinstance(v, (int, float)) and not (isinstance(v, bool) and dtype != "bool")
    if dtype == "complex128":
        ok = all(isinstance(z, list) and len(z) == 2 and all(scalar(x) for x in z) for z in values)
        values = [complex(*z) for z in values] if ok else None
    elif dtype == "bool":
        ok = all(isinstance(v, bool) for v in values)
    elif dtype == "int64":
        ok = all(isinstance(v, int) and not isinstance(v, bool) and -2**63 <= v < 2**63 for v in values)
    else:
        ok = all(scalar(v) for v in values)
    if not ok:
        raise CodecError(f"a {dtype} value that is not one")
    try:
        return np.array(values, dtype=dtype)
    except (OverflowError, ValueError, TypeError) as exc:
        raise CodecError(f"a {dtype} value that is not one ({exc})") from None


def _decode(d, exprs, depth):
    if depth > 64:
        raise CodecError("nested deeper than 64 levels")
    if d is None or isinstance(d, (bool, str, float)):
        return d
    if isinstance(d, int):
        return d
    if not isinstance(d, dict) or len(d) != 1:
        raise CodecError("a value is not a scalar or a one-key object")
    (tag, body), = d.items()
    rec = lambda x: _decode(x, exprs, depth + 1)   # noqa: E731
    if tag == "x":
        return exprs[_kids([body], len(exprs))[0]]
    if tag == "m":
        if not (isinstance(body, list) and len(body) == 3 and all(isinstance(k, int) and k >= 0 for k in body[:2])
                and len(_kids(body[2], len(exprs))) == body[0] * body[1]):
            raise CodecError("a matrix is not [rows, cols, entries]")
        rows, cols, idx = body
        return sp.Matrix(rows, cols, [exprs[i] for i in idx]) if rows and cols else sp.zeros(rows, cols)
    if tag in ("l", "t", "s") and isinstance(body, list):
        items = [rec(x) for x in body]
        return items if tag == "l" else tuple(items) if tag == "t" else set(items)
    if tag == "d" and isinstance(body, dict):
        return {k: rec(x) for k, x in body.items()}
    if tag == "k" and isinstance(body, list) and all(isinstance(p, list) and len(p) == 2 for p in body):
        return {rec(k): rec(x) for k, x in body}
    if tag == "c" and isinstance(body, list) and len(body) == 2 and all(isinstance(x, (int, float)) for x in body):
        return complex(body[0], body[1])
    if tag == "n" and isinstance(body, list) and len(body) == 2 and body[0] in _DTYPES:
        return _numeric(body[0], [body[1]])[0]
    if tag == "a" and isinstance(body, list) and len(body) == 3 and body[0] in _DTYPES and isinstance(body[1], list) \
            and isinstance(body[2], list) and all(isinstance(k, int) and not isinstance(k, bool) and k >= 0
                                                  for k in body[1]):
        dtype, shape, flat = body
        arr = _numeric(dtype, flat)
        if math.prod(shape) != arr.size:
            raise CodecError("an array's values do not fill its shape")
        return arr.reshape(shape)
    raise CodecError(f"unknown value tag {tag!r}")
