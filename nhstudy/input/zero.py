"""Is an expression zero? A numeric test at random points, for expressions too large to simplify.

``numerically_zero(expr, values)`` evaluates the expression at random values of its free symbols
(those in ``values`` fixed to their numbers) and compares it with the size of its terms, so that
roundoff in a sum of large cancelling terms does not count as nonzero. A nonzero value at one
point refutes "identically zero"; zero at every sampled point is strong (not symbolic) evidence.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import sympy as sp

__all__ = ["ZeroTest", "numerically_zero", "random_point"]

RTOL = 1e-9


@dataclass(frozen=True)
class ZeroTest:
    zero: bool
    largest: float            # the largest |value| / scale found
    at: dict | None           # {symbol name: value} where it is largest (None when zero)
    samples: int              # points where the expression could be evaluated


def random_point(symbols, rng, low=0.2, high=0.9) -> dict:
    """Random values for the symbols: generic (away from 0 and from special angles)."""
    return {s: float(rng.uniform(low, high)) * (1 if rng.random() < 0.7 else -1) for s in symbols}


def numerically_zero(expr, values: dict | None = None, *, samples: int = 6, seed: int = 0,
                     rtol: float = RTOL) -> ZeroTest:
    """Evaluate ``expr`` at ``samples`` random points; zero where |expr| <= rtol * max(1, sum of |terms|)."""
    e = sp.sympify(expr)
    fixed = {k if isinstance(k, sp.Symbol) else sp.Symbol(str(k), real=True): sp.Float(v)
             for k, v in (values or {}).items()}
    e = e.xreplace({k: v for k, v in fixed.items() if k in e.free_symbols})
    free = sorted(e.free_symbols, key=lambda s: s.name)
    terms = e.args if isinstance(e, sp.Add) else (e,)
    with np.errstate(all="ignore"):
        f = sp.lambdify(free, [e, sum((sp.Abs(x) for x in terms), sp.Integer(0))], modules="numpy")
        rng = np.random.default_rng(seed)
        worst, where, used = 0.0, None, 0
        for _ in range(samples * 3):
            if used >= samples:
                break
            point = random_point(free, rng)
            try:
                val, scale = (complex(v) for v in f(*point.values()))
            except (ZeroDivisionError, ValueError, TypeError, OverflowError):
                continue
            if not all(math.isfinite(x) for x in (val.real, val.imag, scale.real)):
                continue
            used += 1
            rel = abs(val) / max(1.0, abs(scale))
            if rel > worst:
                worst, where = rel, {s.name: v for s, v in point.items()}
    return ZeroTest(zero=used > 0 and worst <= rtol, largest=worst, at=where if worst > rtol else None,
                    samples=used)
