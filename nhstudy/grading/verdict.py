"""The judgement record every judge returns, and the words for an equivalence.

    {"verdict", "fraction", "equivalence": [parts] | None, "notes": [[parts]], "diagnoses": [...],
     "entries": [...] | None, "review": str | None, "secrets": [sympy], "reference": text | None}
"""
from __future__ import annotations

from ..input.expr import to_text
from .equivalence import MESSAGES, distribution_note

__all__ = ["judgement", "undetermined", "how_parts", "MAX_SHOWN"]

MAX_SHOWN = 300     # characters: a longer formula in a diagnosis is described, not shown


def judgement(verdict, fraction=0.0, **kw):
    out = {"verdict": verdict, "fraction": fraction, "equivalence": None, "notes": [], "diagnoses": [],
           "entries": None, "review": None, "secrets": [], "reference": None}
    out.update(kw)
    return out


def undetermined(why):
    return judgement("undetermined", review=why)


def how_parts(how, env, k=None):
    if how == "distribution":
        return distribution_note(env)
    if how == "scaled":
        return ["A nonzero multiple of the derived expression, which this question accepts: yours is ",
                {"expr": to_text(k)}, " times it."]
    return [MESSAGES[how]]


