"""Which equivalence made an answer right, in words; and the two second chances an answer the
claim refuted gets: equal on the constraint distribution, or (``scale: free``) a nonzero multiple.

Both second chances go through :func:`nhstudy.claims.compare.compare`, the claims engine's own
comparison (symbolic difference first, random points where it is inconclusive).
"""
from __future__ import annotations

import sympy as sp

from ..claims.compare import compare, simplify_difference
from ..input.expr import to_text
from .diagnose import ratio, state_free

__all__ = ["how_equal", "on_distribution", "scaled", "distribution_note", "RANK", "MESSAGES", "values_note"]

RANK = ("identical", "expanded", "trigonometric", "simplified", "distribution", "numeric", "scaled")
MESSAGES = {
    "identical": "Your answer is the derived expression as it stands.",
    "expanded": "Equal after multiplying out: a factored or expanded form of the derived expression.",
    "trigonometric": "Equal by trigonometric identities (such as sin² + cos² = 1, angle sums, double or half "
                     "angles).",
    "simplified": "Equal after simplification (cancelling common factors of a fraction, and identities such as "
                  "sin² + cos² = 1).",
    "numeric": "Equal to within the tolerance at every random state the tool tried; no symbolic simplification "
               "showed it, so the check is numerical.",
}


def how_equal(a, r) -> str:
    """The weakest step that shows a = r: identical, expanded, trigonometric, simplified or numeric."""
    a, r = sp.sympify(a), sp.sympify(r)
    if a == r:
        return "identical"
    d = a - r
    if sp.expand(d) == 0:
        return "expanded"
    if sp.count_ops(d) < 300 and (sp.expand(sp.expand_trig(d)) == 0 or _fu(d) == 0):
        return "trigonometric"
    if simplify_difference(d)[1]:
        return "simplified"
    return "numeric"


def _fu(d):
    from sympy.simplify.fu import fu
    try:
        return sp.expand(fu(d))
    except (TypeError, ValueError, NotImplementedError, RecursionError):  # pragma: no cover - sympy edge
        return d


def weakest(classes) -> str:
    return max(classes, key=RANK.index) if classes else "identical"


def on_distribution(claimed, actual, env, tol=None) -> bool:
    """True when the lists agree on the constraint distribution (A u + b = 0)."""
    if not env.distribution_subs():
        return False
    rec = compare(claimed, actual, env, on_distribution=True, rtol=tol)
    return rec["verdict"] == "confirmed"


def scaled(claimed, actual, env, coordinates, distribution=False, tol=None):
    """The factor k (nonzero, the same for every entry) with claimed = k actual, or None."""
    pairs = [(sp.sympify(c), sp.sympify(a)) for c, a in zip(claimed, actual)]
    if distribution:
        pairs = [(env.on_distribution(c), env.on_distribution(a)) for c, a in pairs]
    ref = next(((c, a) for c, a in pairs if a != 0), None)
    if ref is None:
        return None
    k = ratio(*ref)
    if k is None or k == 0 or not state_free(k, coordinates) or k.has(sp.zoo, sp.nan):
        return None
    rec = compare([c for c, _ in pairs], [k * a for _, a in pairs], env, rtol=tol)
    return k if rec["verdict"] == "confirmed" else None


def distribution_note(env) -> list:
    """Message parts: which velocities the constraints fix (as the handout's constraints say)."""
    subs = env.distribution_subs()
    parts = ["Equal on the constraint distribution, where the constraint"
             + ("s fix " if len(env.derivation.primary.constraint_names) > 1 else " fixes ")]
    for i, (k, v) in enumerate(sorted(subs.items(), key=lambda kv: kv[0].name)):
        if i:
            parts.append(", ")
        parts.append({"eq": [k.name, to_text(v)]})
    parts.append("; every motion stays on it, so the two forms agree along every motion.")
    return parts


def values_note(fixed: dict, references, varied) -> str | None:
    """'Checked with your value m = 2 ...': the parameters the answer does not name were compared at
    the student's numbers; say so for the student's own (varied) values, and for values 0 and 1, at
    which a missing parameter goes unnoticed."""
    refs = [sp.sympify(r) for r in references]

    def matters(k):      # the derived answer still depends on k when every other value is put in
        others = {s: v for s, v in fixed.items() if s != k}
        return any(k in r.xreplace(others).free_symbols for r in refs)
    used = sorted((k.name, v) for k, v in fixed.items()
                  if (k.name in varied or float(v) in (0.0, 1.0)) and matters(k))
    if not used:
        return None
    names = ", ".join(f"{n} = {_num(v)}" for n, v in used)
    return (f"Checked with {names}: your answer does not name {'these parameters' if len(used) > 1 else 'it'}, "
            f"so it is compared at {'these values' if len(used) > 1 else 'this value'}.")


def _num(v) -> str:
    f = float(v)
    return str(int(f)) if f == int(f) else f"{f:g}"
