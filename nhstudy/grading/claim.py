"""A student's answer put into the question's claim, checked by the claims engine.

The check of a question is a claim of the study format; the answer fills its slot (``equals``, or
the kind's own key). The claim is validated by :func:`nhstudy.claims.parse_claims` (problems come
back located in the submission) and decided by the kind's own ``check``.

Parameters: an answer that writes a parameter by name must hold for every value of it; one that
writes the student's number instead is compared at that number. So each parameter the answer does
not name is fixed at the student's value (the claim's ``assume``) on both sides.
"""
from __future__ import annotations

import sympy as sp

from ..claims import parse_claims
from ..core.errors import InputError
from ..input.expr import sym
from .relocate import CLAIM_KEY, Relocated

__all__ = ["run_claim", "parse_claim", "fixed_parameters", "exact"]


def exact(value: float) -> sp.Expr:
    """A parameter value as an exact rational (0.3 -> 3/10), so sin(3/10) - sin(3/10) is 0 exactly."""
    v = float(value)
    return sp.Integer(int(v)) if v == int(v) and abs(v) < 2 ** 53 else sp.Rational(repr(v))


def fixed_parameters(ref, named) -> dict:
    """{symbol: exact value} of every parameter the answer does not write by name."""
    return {sym(k): exact(v) for k, v in ref.values.items() if k not in named}


def parse_claim(item: dict, ref, doc, answer=None, qid: str = "", slot: str = "equals", claim_value=None):
    """(kind module, spec, assume) of a claim mapping, or raise InputError located in ``doc``."""
    aliases, paths = {}, []
    if answer is not None:
        aliases[id(item)] = (answer.container, {slot: answer.key}, (answer.container, answer.key))
        if isinstance(claim_value, dict) and claim_value is not answer.value:
            target = answer.value if isinstance(answer.value, dict) else answer.container
            keys = {k: k for k in claim_value} if isinstance(answer.value, dict) else {}
            aliases[id(claim_value)] = (target, keys, (answer.container, answer.key))
        paths.append((f"{CLAIM_KEY}[0].{slot}", f"answers.{qid}"))
    paths.append((f"{CLAIM_KEY}[0]", f"answers.{qid}"))
    R = Relocated(doc, aliases, paths)
    container = {"equilibria": [{"name": s.name} for s in ref.assignment.equilibria]}
    parsed = parse_claims([item], R, container, CLAIM_KEY, model=ref.model, definitions=ref.assignment.definitions)
    if R.items or not parsed:
        raise InputError(R.items)
    _, kind, spec, assume = parsed[0]
    return kind, spec, assume


def run_claim(q, claim_value, ref, doc, answer, named=()):
    """(record of the kind's check, assume used, spec) for the question's claim with this answer."""
    item = {"name": q.id, **q.check, q.slot: claim_value}
    kind, spec, assume = parse_claim(item, ref, doc, answer, q.id, q.slot, claim_value)
    fixed = {**fixed_parameters(ref, named), **assume}
    rec = kind.check(spec, ref.env, fixed)
    return rec, fixed, spec
