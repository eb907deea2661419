"""``rate``: d/dt of a function along every motion equals an expression.

Numeric figure: max over states of |claimed - tool| / max(1, |claimed|, |tool|, sum of the sizes
of the terms of the tool's rate) (the terms may cancel, so roundoff scales with their sizes).

Checked at random admissible states from the compiled vector field (the study's parameter values),
and symbolically on the constraint distribution where the closed-form accelerations are cheap.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..derive.common import time_derivative
from .compare import decide, relative, simplify_difference, text
from .env import DEFAULT_RTOL

__all__ = ["KEY", "FIELDS", "parse", "check", "check_rate"]

KEY = "rate"
FIELDS = ("equals", "tol")


def parse(ck):
    f = ck.expr(KEY)
    rhs = ck.expr("equals")
    tol = ck.number("tol", positive=True)
    if f is None or rhs is None:
        return None
    return {"f": f, "equals": rhs, "tol": tol}


def check(spec, env, assume):
    return check_rate(spec["f"], spec["equals"], env, assume, spec["tol"])


def _state_function(env, exprs):
    args = env.state_symbols()
    vals = [sp.sympify(e).xreplace(env.values) for e in exprs]
    extra = set().union(*(v.free_symbols for v in vals)) - set(args)
    if extra:
        raise ValueError(f"names without a value: {', '.join(sorted(s.name for s in extra))}")
    return sp.lambdify(args, vals, modules=["numpy"])


def check_rate(f, claimed, env, assume, tol=None):
    rtol = DEFAULT_RTOL if tol is None else tol
    eq = env.derivation.primary
    fe, ce = env.expand(f, assume), env.expand(claimed, assume)
    notes = []
    acc = env.accelerations()
    if acc is not None and assume:
        acc = [a.xreplace(assume) for a in acc]
    diff = None
    if acc is not None:
        actual = time_derivative(fe, eq.q, eq.u, list(acc))
        diff, ok = simplify_difference(env.on_distribution(ce - actual).xreplace(assume or {}))
        if ok:
            return {"verdict": "confirmed", "method": "symbolic", "measured": 0.0, "tol": rtol,
                    "detail": "d/dt along motions (closed-form accelerations, on the constraint distribution) "
                              "minus the claim simplifies to 0"}
        notes.append("symbolic simplification on the distribution left a nonzero expression")
    else:
        notes.append(f"{eq.n} degrees of freedom: checked numerically only (no closed-form accelerations)")
    conflicts = env.assume_conflicts(assume)
    if conflicts:
        return {"verdict": "undetermined", "measured": None, "difference": text(diff) if diff is not None else None,
                "detail": "; ".join(notes + [f"the numeric check runs at the study's parameter values, but the claim "
                                             f"assumes {', '.join(conflicts)}: set the study's parameters to match"])}
    states = env.states()
    args = env.state_symbols()
    grads = [sp.diff(fe, s) for s in args]
    fg = _state_function(env, grads + [ce])
    prob = env.problem
    cs, acts, scales = [], [], []
    with np.errstate(all="ignore"):
        for t, x in states:
            g = np.asarray(fg(t, *x), dtype=complex).reshape(-1)
            xdot = prob.rhs(t, x)
            terms = np.concatenate(([g[0]], g[1:-1] * xdot))
            acts.append(terms.sum())
            cs.append(g[-1])
            scales.append(np.abs(terms).sum())
    # the rate is a sum of terms that may cancel: roundoff is relative to the sum of their sizes
    err = (relative(np.array(cs), np.array(acts)) * np.maximum(1.0, np.maximum(np.abs(cs), np.abs(acts)))
           / np.maximum(1.0, np.maximum(np.maximum(np.abs(cs), np.abs(acts)), scales))) if states else np.zeros(0)
    good = np.isfinite(err) & (np.abs(np.imag(cs)) < 1e-12) if states else np.zeros(0, bool)
    used = int(good.sum())
    measured = float(err[good].max()) if used else float("nan")
    verdict, method, detail = decide(diff, False, measured, used, rtol,
                                     sampled_what="random admissible states (the study's parameter values)",
                                     tried=acc is not None)
    rec = {"verdict": verdict, "method": method if acc is None else f"symbolic+{method}" if verdict != "refuted"
           else method, "measured": measured, "tol": rtol, "samples": used,
           "detail": "; ".join(notes + [detail])}
    if verdict == "refuted":
        if diff is None:
            # numeric only: give the claim minus the tool's rate written with the accelerations named
            from ..input.expr import acc as acc_sym
            named = time_derivative(fe, eq.q, eq.u, [acc_sym(q.name) for q in eq.q])
            diff, _ = simplify_difference(env.on_distribution(ce - named))
            rec["detail"] += "; difference written with the accelerations ddot(q) of the tool's equations"
        rec["difference"] = text(diff)
    return rec
