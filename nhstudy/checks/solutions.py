"""Closed-form trajectories: verified symbolically against our own equations, and numerically
against a simulation started from the closed form at t = 0.

Symbolic: with q(t) substituted (constants and parameters kept as symbols),
    the constraints       A(q) q' + b(q, t)              -> 0
    the kept holonomic    phi(q(t), t)                   -> 0
    the dynamics          q'' - a(q, q', t)              -> 0,  a the accelerations on the
                                                               constraint distribution
are simplified. The residual is "0", or the first non-zero entry is shown (with the entry's
equation), together with its value at the study's constants.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..derive import calculate_accelerations
from ..input.expr import sym, to_text

__all__ = ["symbolic_residual", "closed_form_state", "solution_error", "SYMBOLIC_SECONDS"]

SYMBOLIC_SECONDS = 30.0      # budget of the symbolic check of one closed form (then: the simulation only)


def _simplify(e):
    e = sp.sympify(e)
    if e == 0:
        return e
    try:
        s = sp.simplify(sp.expand_trig(e)) if sp.count_ops(e) < 2000 else sp.cancel(e)
        if s != 0:
            s2 = sp.trigsimp(sp.expand(s))
            s = s2 if sp.count_ops(s2) <= sp.count_ops(s) else s
        return s
    except (RecursionError, NotImplementedError):   # pragma: no cover - sympy edge cases
        return e


def symbolic_residual(equations, spec, accelerations=None):
    """{"symbolic_residual": "0" | text, "entries": {equation: residual text}, "at_constants": float}."""
    eq = equations
    t = eq.t
    names = [qi.name for qi in eq.q]
    q_t = [spec.expr[n] for n in names]
    qd_t = [sp.diff(e, t) for e in q_t]
    qdd_t = [sp.diff(e, t) for e in qd_t]
    subs = dict(zip(eq.q, q_t))
    subs.update(dict(zip(eq.u, qd_t)))
    entries = {}
    if eq.m:
        g = eq.constraint_matrix * sp.Matrix(eq.u) + eq.constraint_affine
        for name, kind, gi in zip(eq.constraint_names, eq.constraint_kinds, g):
            entries[f"constraint {name}"] = gi.xreplace(subs)
    for name, phi in eq.holonomic.items():
        entries[f"holonomic {name}"] = phi.xreplace(subs)
    acc, skipped = accelerations, None
    if acc is None:
        from ..derive.closed_form import closed_form_gate
        skipped = closed_form_gate(eq)
        acc = calculate_accelerations(eq) if skipped is None else None
    for n, a, qdd in zip(names, acc if acc is not None else (), qdd_t):
        entries[f"ddot({n})"] = qdd - a.xreplace(subs)
    from ..input.budget import BudgetExceeded, time_limit
    try:
        with time_limit(SYMBOLIC_SECONDS, "the symbolic check of the closed form"):
            simplified = {k: _simplify(v) for k, v in entries.items()}
    except BudgetExceeded as exc:
        return {"entries": {}, "general_residual": "not decided", "symbolic_residual": "not decided",
                "at_constants": None, "holds_for": "not decided symbolically",
                "note": f"{exc}: the closed form is compared with the simulation only (solution_error)"}
    out = {"entries": {k: to_text(v) for k, v in simplified.items()}, "general_residual": "0"}
    if skipped is not None:
        out["note"] = (f"the equations of motion are checked against the simulation only: the closed-form "
                       f"accelerations are too large to form ({skipped}); the constraints are checked symbolically")
    nonzero = {k: v for k, v in simplified.items() if v != 0}
    if not nonzero:
        out["symbolic_residual"] = "0"
        out["at_constants"] = 0.0
        out["holds_for"] = "all parameter values"
        return out
    k, v = next(iter(nonzero.items()))
    out["general_residual"] = f"{k}: {to_text(v)}"
    # the study's parameter values, exactly (0.3 -> 3/10): a closed form may hold only for them
    exact = {sym(n): sp.nsimplify(val, rational=True) for n, val in eq.parameter_values.items()}
    at_params = {k: _simplify(v.xreplace(exact)) for k, v in nonzero.items()}
    still = {k: v for k, v in at_params.items() if v != 0}
    if not still:
        out["symbolic_residual"] = "0"
        out["at_constants"] = 0.0
        used = sorted({s.name for v in nonzero.values() for s in v.free_symbols} & set(eq.parameter_values))
        out["holds_for"] = "the study's parameter values (" + ", ".join(
            f"{n} = {eq.parameter_values[n]:g}" for n in used) + ")"
        return out
    values = {sym(k): sp.Float(v) for k, v in {**eq.parameter_values, **spec.constants}.items()}
    worst = 0.0
    for tv in np.linspace(0.1, spec.t_end, 7):     # its size at the study's constants, over a few times
        for v in still.values():
            try:
                worst = max(worst, abs(complex(v.xreplace(values).xreplace({t: sp.Float(tv)}).evalf())))
            except (TypeError, ValueError):
                worst = float("inf")
    k, v = next(iter(still.items()))
    out["symbolic_residual"] = f"{k}: {to_text(v)}"
    out["at_constants"] = worst
    out["holds_for"] = "no parameter values shown" if worst > 1e-12 else "the study's constants only"
    if worst < 1e-12:
        out["note"] = ("simplification could not prove the residual zero, but it vanishes numerically (< 1e-12) "
                       "at the study's constants")
    return out


def closed_form_state(problem, spec, times):
    """(samples x 2n) closed-form (q, q') at the given times, with the study's values."""
    eq = problem.equations
    t = eq.t
    values = {sym(k): sp.Float(v) for k, v in {**problem.parameters, **spec.constants}.items()}
    exprs = []
    for qi in eq.q:
        e = spec.expr[qi.name].xreplace(values)
        exprs.append(e)
    exprs += [sp.diff(e, t) for e in exprs[:len(eq.q)]]
    f = sp.lambdify(t, exprs, modules="numpy")
    out = np.empty((len(times), len(exprs)))
    for i, tv in enumerate(times):
        out[i] = np.asarray(f(float(tv)), dtype=float)
    return out


def solution_error(problem, spec, result):
    """max over samples and state entries of |x_sim - x_closed| (absolute)."""
    ref = closed_form_state(problem, spec, result.t)
    err = np.abs(result.X - ref)
    return float(np.max(err)), ref, err


