"""What feedback may show without ``reveal: true``.

The rule: a formula in a student's feedback is the student's own answer, one of their own terms, a
factor between their answer and the right one, or their answer minus the right one when that
difference is made of their own terms only (a sign flipped, a term too many, doubled or halved).
The derived answer is never shown, nor anything that is a constant multiple of it or contains it:
"the difference" of an answer 0, or of an answer twice the right one, would be the answer itself,
so such a difference is not shown; the slip is named in words instead. Numbers derived by the tool
(a value, a threshold) are never shown either; the feedback says "too high" or "too low".

:class:`Disclosure` applies the rule as a last step to every formula in a question's feedback,
whatever produced it, and replaces a diagnosis that fails it by its words-only form.
"""
from __future__ import annotations

import sympy as sp

from ..input.expr import ExprError, parse, to_text
from .diagnose import state_free

__all__ = ["Disclosure"]


class Disclosure:
    def __init__(self, secrets, coordinates, reveal: bool = False):
        """``secrets``: the derived expressions the student did not get right (sympy)."""
        self.reveal = reveal
        self.coordinates = tuple(coordinates)
        self.secrets = [sp.sympify(s) for s in secrets if s is not None and sp.sympify(s) != 0]
        self.texts = {to_text(s) for s in self.secrets if len(to_text(s)) > 2}

    def allows(self, text: str) -> bool:
        if self.reveal or not self.secrets:
            return True
        if any(t in text for t in self.texts):
            return False
        try:
            e = parse(text)
        except ExprError:
            return False
        for s in self.secrets:
            if not s.is_Atom and e.has(s):
                return False
            if e == 0:
                continue
            k = sp.cancel(sp.together(e / s))
            # a multiple of a function of the state gives it away; of a constant, only a number times it
            if k.is_number if state_free(s, self.coordinates) else state_free(k, self.coordinates):
                return False
        return True

    def filter(self, diagnoses: list) -> list:
        out = []
        for d in diagnoses:
            formulas = [f for p in d["parts"] if isinstance(p, dict) for f in ([p["expr"]] if "expr" in p else p["eq"])]
            if all(self.allows(f) for f in formulas):
                out.append(d)
            else:
                out.append({"slip": d["slip"], "parts": [d["plain"]], "plain": d["plain"], "withheld": True})
        return out
