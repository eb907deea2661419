"""The tool's own evidence on a print said to be unreadable: velocity parity of a claimed rate.

On a reversible system (its accelerations even in the velocities: T quadratic, V and the forces
free of the velocities, constraints linear and homogeneous in them, which nhstudy checks at random
admissible states from its own equations) the rate along the motions of a function even in the
velocities is odd in them, and that of an odd function even. A printed rate with a part of the
other parity cannot be right whatever its coefficients: a dot was lost or added in the text. This
does not decide the claim (its reading does); it says whether the print is garbled in a way the
tool can see.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..input.expr import is_velocity
from .compare import evaluate_at, generic_points

__all__ = ["rate_parity_evidence"]

SAMPLES = 12


def _flip(e, velocities):
    return e.xreplace({v: -v for v in velocities})


def _parity(e, velocities, env) -> int | None:
    """+1 even, -1 odd, 0 mixed, None if it cannot be evaluated."""
    even, odd = (e + _flip(e, velocities)) / 2, (e - _flip(e, velocities)) / 2
    syms = sorted(e.free_symbols, key=lambda s: s.name)
    if not syms:
        return 1
    pts = generic_points(syms, SAMPLES, env.rng(31))
    vals = evaluate_at([even, odd, e], syms, pts)
    good = np.all(np.isfinite(vals), axis=1)
    if not good.any():
        return None
    v = vals[good]
    size = np.maximum(1.0, np.abs(v[:, 2]))
    has_even = bool(np.any(np.abs(v[:, 0]) > 1e-9 * size))
    has_odd = bool(np.any(np.abs(v[:, 1]) > 1e-9 * size))
    return 0 if has_even and has_odd else -1 if has_odd else 1


def _reversible(env) -> bool:
    prob = env.problem
    n = prob.n
    states = env.states(8)
    if not states:
        return False
    for t, x in states:
        y = x.copy()
        y[n:] = -y[n:]
        try:
            if prob.m and np.max(np.abs(prob.velocity_residuals(t, y))) > 1e-9:
                return False
            a, b = prob.rhs(t, x)[n:], prob.rhs(t, y)[n:]
        except (ArithmeticError, ValueError):
            return False
        if np.max(np.abs(a - b)) > 1e-8 * max(1.0, float(np.max(np.abs(a)))):
            return False
    return True


def rate_parity_evidence(spec, env, assume) -> str:
    """A sentence on the printed ``rate`` claim's velocity parity, or "" when it says nothing."""
    try:
        f = env.expand(spec["f"], assume, eliminate=False)
        claimed = env.expand(spec["equals"], assume, eliminate=False)
        velocities = {s for s in (f.free_symbols | claimed.free_symbols) if is_velocity(s)}
        if not _reversible(env):
            return ""
        pf, pc = _parity(sp.sympify(f), velocities, env), _parity(sp.sympify(claimed), velocities, env)
    except Exception:  # noqa: BLE001 - evidence is optional; the reading decides
        return ""
    if pf not in (1, -1) or pc is None:
        return ""
    want = "odd" if pf == 1 else "even"
    if pc == 0 or (pc == 1) != (want == "even"):
        return (f"nhstudy's own check agrees that the print is garbled: the system is reversible, so the rate of "
                f"this {'even' if pf == 1 else 'odd'} function of the velocities is {want} in them, and the printed "
                f"form {'mixes even and odd parts' if pc == 0 else 'is not'}")
    return "nhstudy sees no parity defect in the printed form (it cannot confirm the garbling itself)"
