"""Judges of expressions the derivation has: matrices, vectors and scalars (``matrix``), rates and
identities (one expression against a derived one), and conserved quantities (``integral``)."""
from __future__ import annotations

import sympy as sp

from ..input.expr import ExprError, parse, to_text
from .claim import run_claim
from .diagnose import diagnose_expr, diagnose_matrix, slip
from .equivalence import MESSAGES, how_equal, on_distribution, scaled, values_note, weakest
from .independence import energy_dependence
from .verdict import how_parts, judgement, undetermined

__all__ = ["judge_matrix", "judge_expression", "judge_integral", "reference_text"]


# -- matrices, vectors and scalars of the derivation ------------------------------------------------
def _entries(q, parsed, R):
    """[(key, label, answer entry, derived entry)] in order."""
    if q.shape.kind == "matrix":
        out = []
        for i in range(q.shape.rows):
            for j in range(q.shape.cols):
                out.append((f"[{i}][{j}]", f"row {i + 1}, column {j + 1}", parsed.value[i, j], R[i, j]))
        return out
    if q.shape.kind == "vector":
        return [(k, k, parsed.value[k], R[k]) for k in q.shape.keys]
    return [(q.check["matrix"], "", parsed.value, R)]


def judge_matrix(q, parsed, ref, answer, doc):
    rec, fixed, _ = run_claim(q, parsed.claim, ref, doc, answer, parsed.parameters)
    if rec["verdict"] == "undetermined":
        return undetermined("the comparison was inconclusive (no state could be evaluated)")
    env = ref.env
    keep = q.check.get("keep_holonomic") is True
    R = ref.answer(q.id)
    rows = _entries(q, parsed, R)
    a = [env.expand(e, fixed, eliminate=not keep) for _, _, e, _ in rows]
    r = [sp.sympify(e).xreplace(fixed) for _, _, _, e in rows]
    keys = [k for k, *_ in rows]
    if rec["verdict"] == "confirmed":
        wrong = []
    else:
        wrong = list(rec.get("wrong_entries") or keys) if len(keys) > 1 else keys[:]
        wrong = [k for k in wrong if k in keys] or keys[:]
    how, k_scale = {}, None
    for i, key in enumerate(keys):
        if key not in wrong:
            how[key] = how_equal(a[i], r[i])
    if wrong and q.where == "distribution":
        for key in list(wrong):
            i = keys.index(key)
            if on_distribution([a[i]], [r[i]], env, rec.get("tol")):
                wrong.remove(key)
                how[key] = "distribution"
    if wrong and q.scale == "free":
        k_scale = scaled(a, r, env, ref.model.coordinates, distribution=q.where == "distribution" and
                         bool(env.distribution_subs()), tol=rec.get("tol"))
        if k_scale is not None and k_scale != 1:
            wrong, how = [], {key: "scaled" for key in keys}
    n = len(keys)
    right = n - len(wrong)
    fraction = 1.0 if not wrong else (right / n if q.partial == "per_entry" else 0.0)
    verdict = "correct" if not wrong else "partially_correct" if fraction > 0 else "incorrect"
    out = judgement(verdict, fraction, reference=reference_text(q, R, fixed))
    if n > 1:
        out["entries"] = [{"key": key, "label": label, "right": key not in wrong, "how": how.get(key)}
                          for key, label, *_ in rows]
    if not wrong:
        out["equivalence"] = how_parts(weakest([how[k] for k in keys if k in how]), env, k_scale)
    elif n > 1:
        out["notes"].append([f"{right} of {n} entries are right" + (" (per-entry credit)." if q.partial == "per_entry"
                                                                   else "; this question gives no per-entry credit.")])
    note = values_note(fixed, [e for *_, e in rows], ref.assignment.variants.choices)
    if note and not wrong:
        out["notes"].append([note])
    if wrong:
        out["secrets"] = [r[keys.index(k)] for k in wrong]
        out["diagnoses"] = _matrix_diagnoses(q, rows, a, r, wrong, keys, ref)
    return out


def _matrix_diagnoses(q, rows, a, r, wrong, keys, ref):
    coords = ref.model.coordinates
    if q.shape.kind == "matrix":
        A, R = sp.Matrix(q.shape.rows, q.shape.cols, a), sp.Matrix(q.shape.rows, q.shape.cols, r)
        whole = diagnose_matrix(A, R, coords)
        if whole and len(wrong) > 1:
            return whole
    if len(keys) == 1:
        return diagnose_expr(a[0], r[0], coords)
    out = []
    for key in wrong:
        i = keys.index(key)
        label = rows[i][1]
        name = f"entry ({label})" if q.shape.kind == "matrix" else \
            {"constraint": f"the multiplier of {label}", "equation": f"the equation for {label}"}.get(
                q.shape.keyword, f"the {label} entry")
        head = f"{name[0].upper() + name[1:]}: "
        for d in diagnose_expr(a[i], r[i], coords, whole=name):
            if not d.get("whole"):
                parts = list(d["parts"])
                parts[0] = head + parts[0][:1].lower() + parts[0][1:]
                d = dict(d, parts=parts, plain=head + d["plain"][:1].lower() + d["plain"][1:])
            out.append(d)
    return out


def reference_text(q, R, fixed):
    if isinstance(R, sp.MatrixBase):
        return "[" + ", ".join("[" + ", ".join(to_text(sp.sympify(R[i, j]).xreplace(fixed)) for j in range(R.cols))
                               + "]" for i in range(R.rows)) + "]"
    if isinstance(R, dict):
        return {k: to_text(sp.sympify(v).xreplace(fixed)) for k, v in R.items()}
    return to_text(sp.sympify(R).xreplace(fixed)) if R is not None else None


# -- rates and identities: one expression against a derived one ------------------------------------
def judge_expression(q, parsed, ref, answer, doc):
    rec, fixed, _ = run_claim(q, parsed.claim, ref, doc, answer, parsed.parameters)
    env = ref.env
    R = ref.answer(q.id)
    r = sp.sympify(R).xreplace(fixed) if R is not None else None
    a = env.expand(parsed.value, fixed)
    distribution = q.kind == "rate" or (q.kind == "identity" and q.check.get("where") == "distribution")
    if rec["verdict"] == "undetermined":
        return undetermined("the comparison was inconclusive (no state could be evaluated)")
    out = judgement("incorrect", reference=to_text(r) if r is not None else None)
    if rec["verdict"] == "confirmed":
        out.update(verdict="correct", fraction=1.0)
        note = values_note(fixed, [R], ref.assignment.variants.choices) if R is not None else None
        if note:
            out["notes"].append([note])
        if r is not None:
            h = how_equal(a, r)
            if h == "numeric" and distribution and how_equal(env.on_distribution(a), r) != "numeric":
                h = "distribution"
            out["equivalence"] = how_parts(h, env)
        else:
            out["equivalence"] = [MESSAGES["numeric" if rec.get("method") == "numeric" else "simplified"]]
        return out
    if r is None:
        return out
    ad = env.on_distribution(a) if distribution else a
    if q.scale == "free":
        k = scaled([ad], [r], env, ref.model.coordinates)
        if k is not None:
            out.update(verdict="correct", fraction=1.0, equivalence=how_parts("scaled", env, k))
            return out
    out["secrets"] = [r]
    out["diagnoses"] = diagnose_expr(ad, r, ref.model.coordinates)
    return out


# -- conserved quantities ---------------------------------------------------------------------------
def judge_integral(q, parsed, ref, answer, doc):
    rec, fixed, _ = run_claim(q, parsed.claim, ref, doc, answer, parsed.parameters)
    if rec["verdict"] == "undetermined":
        return undetermined("the comparison was inconclusive (no state could be evaluated)")
    if rec["verdict"] == "confirmed":
        dep = energy_dependence(parsed.value, ref.env)
        if dep == "constant":
            return judgement("incorrect", diagnoses=[slip("constant", [
                "A constant is conserved trivially; the question asks for a quantity that changes from one motion "
                "to another."], "A constant is conserved trivially.")])
        if dep == "energy":
            return judgement("incorrect", diagnoses=[slip("energy", [
                "This is conserved, but it is the energy (or a function of the energy alone); the question asks for "
                "another conserved quantity."], "This is the energy, or a function of it alone.")])
        how = "symbolically" if "symbolic" in str(rec.get("method")) else "at every random state the tool tried"
        return judgement("correct", 1.0, equivalence=[
            f"Its rate of change along every motion is 0 ({how}), and it is not a function of the energy alone."])
    parts = ["It is not conserved."]
    d = rec.get("difference")
    rate = _negated(d)
    if rate is not None:
        parts = ["It is not conserved: along the motions, its rate of change is ", {"expr": rate}, "."]
    return judgement("incorrect", diagnoses=[slip("not_conserved", parts, "It is not conserved.")])


def _negated(text):
    if not isinstance(text, str) or len(text) > 600:
        return None
    try:
        return to_text(-parse(text))
    except ExprError:
        return None
