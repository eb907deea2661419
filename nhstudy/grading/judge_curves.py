"""The judge of closed-form trajectories (``solution: true``): the claims engine checks the equations
of motion; this adds the initial values the question prescribes, and what is left when a wrong curve
is put into the constraints and the equations."""
from __future__ import annotations

import sympy as sp

from ..claims.compare import compare, simplify_difference
from ..input.expr import TIME, sym, to_text
from .claim import run_claim
from .diagnose import slip
from .verdict import MAX_SHOWN, judgement, undetermined

__all__ = ["judge_solution"]


# -- closed-form trajectories -----------------------------------------------------------------------
def judge_solution(q, parsed, ref, answer, doc):
    rec, fixed, _ = run_claim(q, parsed.claim, ref, doc, answer, parsed.parameters)
    if rec["verdict"] == "undetermined":
        return undetermined("the comparison was inconclusive (no sample time could be evaluated)")
    if rec["verdict"] == "refuted":
        return judgement("incorrect", diagnoses=_residuals(parsed, ref, fixed, rec))
    initial = q.extras.get("initial") or {}
    wrong = []
    if initial:
        env = ref.env
        keys = sorted(initial)
        at0 = []
        for k in keys:
            c = k[4:-1] if k.startswith("dot(") else k
            e = parsed.value.get(c, sym(c))
            at0.append((sp.diff(e, TIME) if k.startswith("dot(") else e).xreplace({TIME: 0}).xreplace(fixed))
        want = [sp.sympify(initial[k]).xreplace(fixed) for k in keys]
        for k, got, w in zip(keys, at0, want):
            if compare([got], [w], env)["verdict"] != "confirmed":
                wrong.append((k, got, w))
    if wrong:
        diags = [slip("initial", [f"It solves the equations of motion, but at t = 0 it gives {k} = ", {"expr": to_text(g)},
                                  ", not the prescribed ", {"expr": to_text(w)}, "."],
                      f"It solves the equations of motion, but not the initial value of {k}.") for k, g, w in wrong]
        return judgement("incorrect", diagnoses=diags)
    how = "symbolically" if rec.get("method") == "symbolic" else "at random times"
    return judgement("correct", 1.0, equivalence=[
        f"It satisfies the equations of motion and the constraints ({how})"
        + (", and the initial conditions." if initial else ".")])


def _residuals(parsed, ref, fixed, rec):
    """What is left when the curve is put into the constraints and the equations of motion."""
    env = ref.env
    eq = env.derivation.primary
    diags = []
    for key, text in sorted((rec.get("difference") or {}).items()):
        if key.startswith("constraint") and text != "0":
            small = isinstance(text, str) and len(text) <= MAX_SHOWN and not text.startswith("(")
            diags.append(slip("constraint", ["Along your curve the constraint does not hold: it leaves "]
                              + ([{"expr": text}] if small else ["a nonzero residual"]) + ["."],
                              "Along your curve the constraint does not hold."))
    acc = env.accelerations()
    if acc is None:
        return diags or [slip("residual", ["Your curve does not satisfy the equations of motion."],
                              "Your curve does not satisfy the equations of motion.")]
    qs = {c: env.expand(e, fixed, eliminate=False) for c, e in parsed.value.items()}
    curve = {}
    for qi, ui in zip(eq.q, eq.u):
        curve[qi], curve[ui] = qs[qi.name], sp.diff(qs[qi.name], TIME)
    for qi, ai in zip(eq.q, acc):
        res, zero = simplify_difference(sp.diff(qs[qi.name], TIME, 2) - sp.sympify(ai).xreplace(fixed).xreplace(curve))
        if zero:
            continue
        text = to_text(res)
        parts = [f"The equation of motion for {qi.name} does not hold along your curve: the second derivative of "
                 f"your {qi.name}(t) minus the acceleration the equations give is "] + \
            ([{"expr": text}] if len(text) <= MAX_SHOWN else ["a long nonzero expression"]) + ["."]
        diags.append(slip("residual", parts, f"The equation of motion for {qi.name} does not hold along your curve."))
    return diags
