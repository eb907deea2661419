"""Judges of numbers at equilibria: a value (at a point or along a family) and stability (a word, or
the family value where it changes). The derived numbers are never shown, only which way the answer
is off."""
from __future__ import annotations

import sympy as sp

from ..input.expr import sym
from .claim import parse_claim, run_claim
from .diagnose import diagnose_number, slip
from .verdict import judgement, undetermined

__all__ = ["judge_value", "judge_stability"]


# -- numbers at equilibria ------------------------------------------------------------------------
def judge_value(q, parsed, ref, answer, doc):
    rec, fixed, _ = run_claim(q, parsed.claim, ref, doc, answer, parsed.parameters)
    if rec["verdict"] == "undetermined":
        return undetermined("the equilibrium has no point to compare at")
    tol = float(rec.get("tol") or 1e-8)
    pts = ref.answer(q.id) or []
    reference = _numbers_text(pts)
    if rec["verdict"] == "confirmed":
        where = "the point" if len(pts) == 1 else f"every one of the {len(pts)} points of the family"
        return judgement("correct", 1.0, reference=reference,
                         equivalence=[f"Within the tolerance {tol:g} of the derived value at {where}."])
    from ..claims.value import _value, points_of
    states, _ = points_of(ref.env, q.check["at"], _range(q.check))
    mine = [_value(ref.env, ref.env.expand(parsed.value, fixed), p["state"]) for p in states or []]
    theirs = [v for _, v in pts]
    if len(mine) == 1 and theirs:
        diags = diagnose_number(mine[0], theirs[0], tol)
    else:
        diags = _family_slips(mine, theirs, tol)
    return judgement("incorrect", diagnoses=diags, reference=reference)


def _family_slips(mine, theirs, tol):
    pairs = [(a, b) for a, b in zip(mine, theirs) if abs(b) > tol]
    if pairs:
        ks = [a / b for a, b in pairs]
        if max(ks) - min(ks) <= 1e-6 * max(1.0, abs(ks[0])) and abs(ks[0] - 1) > 1e-6:
            k = ks[0]
            named = {2.0: "twice", 0.5: "half", -1.0: "minus", -2.0: "minus twice", -0.5: "minus half"}
            word = next((w for v, w in named.items() if abs(k - v) <= 1e-6 * abs(v)), None)
            text = (f"Your expression is {word} the right value at every point of the family" if word else
                    "Your expression is off by the same constant factor at every point of the family") + \
                ("" if word is None or "minus" in word else " (a factor of 2)") + "."
            return [slip("sign" if word == "minus" else "factor", [text], text)]
    bad = sum(1 for a, b in zip(mine, theirs) if abs(a - b) > tol)
    text = f"Your expression differs from the derived value at {bad} of the {len(theirs)} points of the family."
    return [slip("differs", [text], text)]


def _numbers_text(pts):
    if not pts:
        return None
    if len(pts) == 1:
        return f"{pts[0][1]:.6g}"
    return "; ".join(f"{v:.6g} at {f:.4g}" for f, v in pts[:6]) + (" ..." if len(pts) > 6 else "")


def _range(check):
    r = check.get("range")
    return (float(r[0]), float(r[1])) if isinstance(r, list) and len(r) == 2 else None


# -- stability ---------------------------------------------------------------------------------------
def judge_stability(q, parsed, ref, answer, doc):
    if "stable" in q.extras:
        return _judge_threshold(q, parsed, ref, answer, doc)
    rec, _, _ = run_claim(q, parsed.claim, ref, doc, answer, parsed.parameters)
    word = ref.answer(q.id)
    if rec["verdict"] == "confirmed":
        return judgement("correct", 1.0, reference=word, equivalence=["The tool finds the same from the reduced "
                                                                        "eigenvalues at every point."])
    if rec["verdict"] == "refuted":
        return judgement("incorrect", reference=word,
                         diagnoses=[slip("stability", ["The tool's reduced eigenvalues say otherwise."],
                                          "The tool's reduced eigenvalues say otherwise.")])
    return undetermined("the tool could not decide the stability at every point")


def _judge_threshold(q, parsed, ref, answer, doc):
    fixed = {sym(k): v for k, v in ref.values.items()}
    try:
        a = float(sp.sympify(parsed.value).xreplace(fixed).evalf())
    except (TypeError, ValueError):
        return judgement("incorrect", diagnoses=[slip("not_real", ["Your value is not a real number."],
                                                         "Your value is not a real number.")])
    name, tol, above = q.check["stability"], q.extras["tol"], q.extras["stable"] == "above"
    notes = [] if sp.sympify(parsed.value).is_Number else [[f"Your value with your numbers: {a:.4g}."]]
    threshold = ref.answer(q.id)
    reference = f"{threshold[0]:.4g}" if threshold else None
    rec = ref.env.equilibria.get(name) or {}
    fam = [p["family"] for p in rec.get("points", []) if p.get("status") == "ok" and p.get("family") is not None]
    if not fam:
        return undetermined(f"the equilibrium '{name}' has no point with a solution")
    lo, hi = min(fam), max(fam)
    low_word, high_word = ("unstable", "stable") if above else ("stable", "unstable")
    sides = []
    for word, a0, b0 in ((low_word, lo, a - tol), (high_word, a + tol, hi)):
        if b0 <= a0:
            sides.append("empty")
            continue
        item = {"name": q.id, "stability": name, "equals": word, "range": [float(a0), float(b0)]}
        kind, spec, assume = parse_claim(item, ref, doc)
        sides.append(kind.check(spec, ref.env, assume)["verdict"])
    if sides[0] in ("confirmed", "empty") and sides[1] in ("confirmed", "empty") and sides != ["empty", "empty"] \
            and lo - tol <= a <= hi + tol:
        return judgement("correct", 1.0, reference=reference, notes=notes, equivalence=[
            f"Within {tol:g} of where the tool finds the stability change: {low_word} below, {high_word} above, "
            f"along the family."])
    if "undetermined" in sides:
        return undetermined("the tool could not decide the stability near your value")
    diags = diagnose_number(a, threshold[0], tol) if threshold else []
    if not diags or diags[0]["slip"] in ("too_high", "too_low"):
        high = sides[0] == "refuted"
        text = (f"Your value is too {'high' if high else 'low'}: the tool finds points "
                f"{'below' if high else 'above'} it (by more than {tol:g}) where the motion is already "
                f"{high_word if high else low_word}.")
        if not lo - tol <= a <= hi + tol:
            text = f"Your value is outside the range the tool followed the family over ({lo:g} to {hi:g})."
        diags = [slip("too_high" if high else "too_low", [text], text)]
    return judgement("incorrect", diagnoses=diags, reference=reference, notes=notes)
