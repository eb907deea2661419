"""The safe expression language of system and study files.

Expressions are parsed with Python's ``ast`` and walked through an allow-list:
numbers, names, ``+ - * / **``, unary minus/plus, parentheses and calls to a
fixed set of functions. Nothing is ever passed to ``eval``, ``exec`` or
``sympify`` of raw text. Every name becomes a real sympy ``Symbol`` (``I``,
``E``, ``S``, ``N``, ``Q``, ``beta`` ... are the user's, never sympy built-ins),
``pi`` is π, ``t`` is time and ``dot(q)`` is the velocity of coordinate ``q``.

The printer :func:`to_text` writes expressions back into the same language.
"""
from __future__ import annotations

import ast
import cmath
import keyword
import math
import unicodedata
from functools import lru_cache

import sympy as sp
from sympy.printing.str import StrPrinter

__all__ = [
    "ExprError", "parse", "to_text", "sym", "vel", "acc", "TIME", "FUNCTIONS",
    "MAX_LENGTH", "is_velocity", "velocity_of", "not_real_at", "coefficient_digits", "MAX_COEFFICIENT_DIGITS",
]

MAX_LENGTH = 20_000
MAX_DEPTH = 100    # nesting levels (a long sum or product counts as one): sympy recurses per level
MAX_POWER = 64          # integer exponents above this (in magnitude) are refused
MAX_INTEGER = 10**15    # integer literals above this are refused
MAX_RESULT_BITS = 4096  # a power of numbers may not produce a larger number

FUNCTIONS = {
    "sin": sp.sin, "cos": sp.cos, "tan": sp.tan,
    "asin": sp.asin, "acos": sp.acos, "atan": sp.atan, "atan2": sp.atan2,
    "sinh": sp.sinh, "cosh": sp.cosh, "tanh": sp.tanh,
    "exp": sp.exp, "log": sp.log, "sqrt": sp.sqrt, "Abs": sp.Abs, "sign": sp.sign,
}
_ARITY = {name: 1 for name in FUNCTIONS}
_ARITY["atan2"] = 2


class ExprError(ValueError):
    """An expression that is not in the language; ``str()`` says why."""


@lru_cache(maxsize=None)
def sym(name: str) -> sp.Symbol:
    """The real symbol for a coordinate, parameter or other user name."""
    return sp.Symbol(name, real=True)


def vel(name: str) -> sp.Symbol:
    """The velocity symbol ``dot(name)``."""
    return sym(f"dot({name})")


def acc(name: str) -> sp.Symbol:
    """The acceleration symbol ``ddot(name)`` (internal; not in the input language)."""
    return sym(f"ddot({name})")


TIME = sym("t")


def is_velocity(s: sp.Symbol) -> bool:
    return s.name.startswith("dot(") and s.name.endswith(")")


def velocity_of(s: sp.Symbol) -> str:
    return s.name[4:-1]


def parse(text, *, allow_dot: bool = True, max_length: int = MAX_LENGTH) -> sp.Expr:
    """Parse ``text`` into a sympy expression, or raise :class:`ExprError`.

    ``max_length`` is for nhstudy's own cache entries (large derived expressions); every other
    limit is the same for them as for a user's file."""
    if isinstance(text, bool):
        raise ExprError(f"found the boolean {text!r}; expected a number or an expression")
    if isinstance(text, (int, float)):
        return _number(text)
    if not isinstance(text, str):
        from ..core.errors import brief
        raise ExprError(f"found {type(text).__name__} {brief(text)}; expected an expression string")
    if len(text) > max_length:
        raise ExprError(f"expression of {len(text)} characters is longer than the limit of {max_length}")
    if not text.strip():
        raise ExprError("found an empty expression; expected e.g. 'm*g*y'")
    _ascii(text)
    kw = next((w for w in _words(text) if keyword.iskeyword(w)), None)
    if kw:
        raise ExprError(f"'{kw}' is a reserved word and cannot be a name; use another name such as '{kw}_'")
    lines = text.strip().splitlines()
    if len(lines) > 1:
        # a YAML block scalar (>- or |) keeps the line breaks of more-indented lines: inside an
        # expression a line break is only a space
        text = " ".join(line.strip() for line in lines)
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        where = (f" (the expression spans {len(lines)} lines of a YAML block, joined with spaces: column "
                 f"{exc.offset or 0} of {text.strip()[:60]!r}...)" if len(lines) > 1 else "")
        raise ExprError(f"syntax error at column {exc.offset or 0}: {exc.msg}{where}") from None
    except (ValueError, RecursionError, MemoryError):
        raise ExprError("expression could not be parsed (too deeply nested or malformed)") from None
    result = _Walker(allow_dot).visit(tree.body, 0)
    if result.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
        raise ExprError("the expression is undefined (a division by zero or an infinite value)")
    _check_result(result)
    return result


def _ascii(text):
    """Names are ASCII: Python would NFKC-normalise a Unicode name (bold 𝐭 becomes time t)."""
    for col, ch in enumerate(text, 1):
        if ord(ch) > 127:
            name = unicodedata.name(ch, "")
            folded = unicodedata.normalize("NFKC", ch)
            hint = (f"; it would read as '{folded}': write '{folded}' if that is meant" if folded.isascii()
                    and folded.strip() else "")
            raise ExprError(f"non-ASCII character '{ch}' (U+{ord(ch):04X}{' ' + name if name else ''}) at column "
                            f"{col}; names are ASCII letters, digits and _{hint}")


def _check_result(e):
    """Refuse what is not a real expression of real symbols, or too large an integer power (after
    sympy combined nested powers, such as ((x**8)**8)**8)."""
    if e.has(sp.I):
        raise ExprError("the expression is not real (it evaluates to a complex number, such as sqrt(-1) or "
                        "log(-1)); expected a real expression")
    for sub in sp.preorder_traversal(e):
        if sub.is_Pow:
            if sub.exp.is_Number and abs(sub.exp) > MAX_POWER:
                raise ExprError(f"the power {sub.exp} (after combining nested powers) is larger than the "
                                f"limit {MAX_POWER}")
            if not sub.exp.is_integer and _never_nonnegative(sub.base):
                raise ExprError(f"{to_text(sub)} is not a real number" if sub.base.is_number else
                                f"{to_text(sub)} is not real for any real values of its names (the base is "
                                f"negative)")
        elif isinstance(sub, sp.log) and _never_positive(sub.args[0]):
            raise ExprError(f"{to_text(sub)} is not real for any real values of its names")
        if sub.is_number and not sub.is_Atom or sub.is_Integer or sub.is_Rational:
            why = _unreal_number(sub)
            if why:
                raise ExprError(f"{_short(sub)} {why}")


MAX_COEFFICIENT_DIGITS = 300       # numbers of a multiplied-out expression stay within the floats


def coefficient_digits(e, _memo=None) -> float:
    """An upper estimate of log10 of the largest number in ``sp.expand(e)`` (without expanding):
    (x + 1e308)**23 would hold 1e7084, which no float and no printed text can carry."""
    memo = {} if _memo is None else _memo
    if e in memo:
        return memo[e]
    if e.is_Number:
        v = abs(e)
        d = 0.0 if v == 0 else max(0.0, math.log10(float(v.p)) - math.log10(float(v.q))) \
            if e.is_Rational and not e.is_Integer and max(abs(e.p), e.q) < 10 ** 300 else \
            max(0.0, math.log10(abs(int(e)))) if e.is_Integer and e != 0 else 0.0
    elif e.is_Add:
        d = max((coefficient_digits(a, memo) for a in e.args), default=0.0) + math.log10(max(1, len(e.args)))
    elif e.is_Mul:
        d = sum(coefficient_digits(a, memo) for a in e.args)
    elif e.is_Pow and e.exp.is_Integer and e.exp > 0:
        d = coefficient_digits(e.base, memo) * int(e.exp)
    else:
        d = 0.0                      # a function's arguments are multiplied out on their own
        for a in e.args:
            coefficient_digits(a, memo)
    memo[e] = d
    return d


def _short(e) -> str:
    if e.is_Rational and max(abs(int(e.p)), int(e.q)).bit_length() > 300:
        digits = int(max(abs(int(e.p)), int(e.q)).bit_length() * 0.30103) + 1
        return f"a number of about {digits} digits"
    text = to_text(e)
    return text if len(text) <= 80 else text[:77] + "..."


_CMATH = {sp.sin: cmath.sin, sp.cos: cmath.cos, sp.tan: cmath.tan, sp.asin: cmath.asin, sp.acos: cmath.acos,
          sp.atan: cmath.atan, sp.sinh: cmath.sinh, sp.cosh: cmath.cosh, sp.tanh: cmath.tanh, sp.exp: cmath.exp,
          sp.log: cmath.log}


def approx(e) -> complex:
    """The value of an expression without free symbols, in double precision, or OverflowError
    (beyond the floats) / ValueError (undefined). Never sympy's evalf: a tower such as
    exp(exp(exp(exp(10)))) would make it work with numbers of millions of digits."""
    if e.is_Integer or e.is_Rational:
        v = complex(e.p / e.q)
    elif e.is_Float:
        v = complex(float(e))
    elif e is sp.pi:
        v = complex(math.pi)
    elif e is sp.E:
        v = complex(math.e)
    elif e is sp.I:
        v = 1j
    elif e.is_Add:
        v = sum((approx(a) for a in e.args), 0j)
    elif e.is_Mul:
        v = 1 + 0j
        for a in e.args:
            v *= approx(a)
    elif e.is_Pow:
        b, x = approx(e.base), approx(e.exp)
        if b == 0 and x.real < 0:
            raise ValueError("division by zero")
        v = (b.real ** x.real + 0j) if b.imag == 0 and x.imag == 0 and (b.real >= 0 or x.real == int(x.real)) \
            else b ** x
    elif type(e) in _CMATH:
        v = _CMATH[type(e)](approx(e.args[0]))
    elif isinstance(e, sp.atan2):
        y, x = approx(e.args[0]), approx(e.args[1])
        v = complex(math.atan2(y.real, x.real)) if y.imag == 0 and x.imag == 0 else complex("nan")
    elif isinstance(e, sp.Abs):
        v = complex(abs(approx(e.args[0])))
    elif isinstance(e, sp.sign):
        a = approx(e.args[0])
        v = complex((a.real > 0) - (a.real < 0)) if a.imag == 0 else complex("nan")
    else:
        raise ValueError(f"{type(e).__name__} cannot be evaluated")
    if not (math.isfinite(v.real) and math.isfinite(v.imag)):
        raise OverflowError("beyond the range of floating point numbers")
    return v


def _unreal_call(name, args) -> str | None:
    try:
        values = [approx(a) for a in args]
        if name == "sqrt":
            v = cmath.sqrt(values[0])
        elif name == "Abs":
            v = complex(abs(values[0]))
        elif name == "sign":
            v = 0j
        elif name == "atan2":
            if values[0] == 0 and values[1] == 0:
                raise ValueError("atan2(0, 0)")
            v = complex(math.atan2(values[0].real, values[1].real))
        else:
            v = _CMATH[FUNCTIONS[name]](values[0])
        if not (math.isfinite(v.real) and math.isfinite(v.imag)):
            raise OverflowError
    except OverflowError:
        return "is too large a number (beyond about 1.8e308)"
    except (ValueError, ZeroDivisionError, TypeError, KeyError):
        return "is not a defined real number"
    return None


def _unreal_number(e) -> str | None:
    """Why a number (an expression without names) is not a real number of double precision, or None."""
    try:
        v = approx(e)
    except OverflowError:
        return "is too large a number (beyond about 1.8e308)"
    except (ValueError, ZeroDivisionError, TypeError):
        return "is not a defined real number"
    if abs(v.imag) > 1e-12 * max(1.0, abs(v.real)):
        return "is not a real number"
    return None


def _small(e, limit=60):
    for k, _ in enumerate(sp.preorder_traversal(e)):
        if k >= limit:
            return False
    return True


def _never_nonnegative(base):
    return _small(base) and base.is_negative is True


def _never_positive(arg):
    return _small(arg) and arg.is_nonpositive is True


def not_real_at(expr, values: dict) -> str | None:
    """Why a part of ``expr`` that depends on parameters only is not a real, finite number at their
    ``values`` ({name: float}), or None. (Parts that depend on the state are watched while
    integrating: nhstudy.simulate leaves the domain with a recorded failure.)"""
    for sub in sp.preorder_traversal(expr):
        if sub.is_Atom or not (sub.is_Pow or isinstance(sub, sp.Function)):
            continue
        names = sub.free_symbols
        if not names or any(s.name not in values for s in names):
            continue
        why = _unreal_number(sub.xreplace({s: sp.Float(values[s.name]) for s in names}))
        if why:
            shown = ", ".join(f"{s.name} = {values[s.name]:g}" for s in sorted(names, key=lambda s: s.name))
            return f"{_short(sub)} {why} at the parameter values ({shown})"
    return None


def _words(text):
    word = ""
    for ch in text + " ":
        if ch.isalnum() or ch == "_":
            word += ch
        else:
            if word:
                yield word
            word = ""


def _number(value) -> sp.Expr:
    if isinstance(value, bool):
        raise ExprError(f"found the boolean {value!r}; expected a number")
    if isinstance(value, int):
        if abs(value) > MAX_INTEGER:
            raise ExprError(f"integer {value} is larger than the limit {MAX_INTEGER}")
        return sp.Integer(value)
    if isinstance(value, float):
        if value != value or value in (float("inf"), float("-inf")):
            raise ExprError(f"found {value}; expected a finite number")
        if value == int(value) and abs(value) < 2**53:
            return sp.Integer(int(value))
        return sp.Rational(repr(value))
    if isinstance(value, complex):
        raise ExprError(f"found the complex number {value!r}; expected a real number")
    raise ExprError(f"found {value!r}; expected a number")


class _Walker:
    def __init__(self, allow_dot: bool):
        self.allow_dot = allow_dot

    def visit(self, node, depth):
        if depth > MAX_DEPTH:
            raise ExprError(f"expression nested deeper than {MAX_DEPTH} levels")
        method = getattr(self, "visit_" + type(node).__name__, None)
        if method is None:
            raise ExprError(f"'{_describe(node)}' is not allowed; expected numbers, names, + - * / **, "
                            f"parentheses and calls to {', '.join(sorted(FUNCTIONS))} or dot(q)")
        return method(node, depth + 1)

    def visit_Constant(self, node, depth):
        return _number(node.value)

    def visit_Name(self, node, depth):
        if node.id == "pi":
            return sp.pi
        if node.id in FUNCTIONS or node.id == "dot":
            raise ExprError(f"'{node.id}' is a function; call it as {node.id}(...)")
        if node.id.startswith("__"):
            raise ExprError(f"name '{node.id}' is not allowed (names may not start with '__')")
        return sym(node.id)

    def visit_UnaryOp(self, node, depth):
        operand = self.visit(node.operand, depth)
        if isinstance(node.op, ast.USub):
            return -operand
        if isinstance(node.op, ast.UAdd):
            return operand
        raise ExprError(f"operator '{_describe(node)}' is not allowed; expected + - * / **")

    def _chain(self, node, depth, kinds):
        """a + b - c + ... (or a * b / c ...) as one n-ary sum (product): a long sum is a chain of
        ast nodes as deep as it has terms, but not a deep expression."""
        items = []
        while isinstance(node, ast.BinOp) and type(node.op) in kinds:
            items.append((type(node.op), node.right))
            node = node.left
        args = [self.visit(node, depth)]
        for kind, right in reversed(items):
            value = self.visit(right, depth)
            if kind is ast.Sub:
                value = -value
            elif kind is ast.Div:
                if value == 0:
                    raise ExprError("division by zero")
                value = 1 / value
            args.append(value)
        return sp.Add(*args) if kinds[0] is ast.Add else sp.Mul(*args)

    def visit_BinOp(self, node, depth):
        ops = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}
        kind = type(node.op)
        if kind not in ops:
            raise ExprError(f"operator '{_OPNAMES.get(kind, kind.__name__)}' is not allowed; expected + - * / **")
        if kind in (ast.Add, ast.Sub):
            return self._chain(node, depth, (ast.Add, ast.Sub))
        if kind in (ast.Mult, ast.Div):
            return self._chain(node, depth, (ast.Mult, ast.Div))
        left = self.visit(node.left, depth)
        right = self.visit(node.right, depth)
        # power: refuse huge integer powers before sympy computes them
        if right.is_Number and abs(right) > MAX_POWER:
            raise ExprError(f"exponent {right} is larger than the limit {MAX_POWER}")
        if left.has(sp.nan, sp.zoo) or right.has(sp.nan, sp.zoo):
            raise ExprError("the expression is undefined (a division by zero or an infinite value)")
        if right.is_Integer and not left.is_Number:
            # before sympy combines (x**8)**8 or distributes (1e308*m)**23 = 1e7084*m**23
            if left.is_Pow and left.exp.is_Integer and abs(left.exp * right) > MAX_POWER:
                raise ExprError(f"the power {left.exp * right} (after combining nested powers) is larger than the "
                                f"limit {MAX_POWER}")
            if coefficient_digits(left) * abs(int(right)) > MAX_COEFFICIENT_DIGITS:
                raise ExprError(f"({_short(left)})**{right} would hold numbers beyond the floats (more than "
                                f"{MAX_COEFFICIENT_DIGITS} digits); scale it, or name a large number as a parameter")
        if left.is_Number and right.is_Number and left != 0:
            # a power of numbers is evaluated at once: bound the size of the result
            size = float(abs(right)) * max(abs(sp.log(abs(left), 2).evalf(5)), 1)
            if size > MAX_RESULT_BITS:
                raise ExprError(f"the number {left}**{right} would have about {int(size)} bits; "
                                f"the limit is {MAX_RESULT_BITS}")
        return sp.Pow(left, right)

    def visit_Call(self, node, depth):
        if not isinstance(node.func, ast.Name):
            raise ExprError(f"'{_describe(node.func)}(...)' is not allowed; only calls of "
                            f"{', '.join(sorted(FUNCTIONS))} or dot(q)")
        name = node.func.id
        if node.keywords:
            raise ExprError(f"{name}() takes no keyword arguments")
        if name == "dot":
            if not self.allow_dot:
                raise ExprError("dot(...) is not allowed here: this expression may depend on positions only")
            if len(node.args) != 1 or not isinstance(node.args[0], ast.Name):
                raise ExprError("dot() takes exactly one coordinate name, as in dot(x)")
            return vel(node.args[0].id)
        if name not in FUNCTIONS:
            raise ExprError(f"unknown function '{name}'; the functions are {', '.join(sorted(FUNCTIONS))} and dot")
        if len(node.args) != _ARITY[name]:
            raise ExprError(f"{name}() takes {_ARITY[name]} argument(s), found {len(node.args)}")
        args = [self.visit(a, depth) for a in node.args]
        if all(a.is_number for a in args):
            # a function of numbers: sympy would evaluate it at once, with as many digits as the
            # number needs (exp(exp(exp(10)))); measured in floats first, refused past them
            why = _unreal_call(name, args)
            if why:
                raise ExprError(f"{name}({', '.join(_short(a) for a in args)}) {why}")
        value = FUNCTIONS[name](*args)
        if value.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
            raise ExprError(f"{name}({', '.join(_short(a) for a in args)}) is undefined")
        return value


_OPNAMES = {ast.FloorDiv: "//", ast.Mod: "%", ast.MatMult: "@", ast.BitAnd: "&", ast.BitOr: "|",
            ast.BitXor: "^", ast.LShift: "<<", ast.RShift: ">>"}


def _describe(node) -> str:
    try:
        return ast.unparse(node)[:60]
    except Exception:  # pragma: no cover - ast.unparse handles every parsed node
        return type(node).__name__


class _Printer(StrPrinter):
    """Prints sympy expressions in the input language."""

    def _print_Exp1(self, expr):
        return "exp(1)"

    def _print_ImaginaryUnit(self, expr):
        raise ExprError("the expression became complex; it cannot be written in the real expression language")

    def _print_Symbol(self, expr):
        return expr.name

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Infinity(self, expr):
        return "inf"


_PRINTER = _Printer()


def to_text(expr) -> str:
    """Write a sympy expression (or number) in the input language."""
    if not isinstance(expr, sp.Basic):
        expr = sp.Float(expr) if isinstance(expr, float) else sp.Integer(int(expr))
    return _PRINTER.doprint(expr)
