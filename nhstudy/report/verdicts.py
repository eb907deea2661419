"""Claims counted by what they say about the paper (records only: no sympy, no solvers).

    confirmed     the claim holds as printed
    refuted       an error: refuted as printed, and no repair the study names rescues it
    typo          refuted as printed, confirmed with a small repair the study names (``typo: true``)
    undetermined  not decided; of them ``unreadable``: the printed form is garbled text, and the
                  verdict of its reading stands next to it
"""
from __future__ import annotations

__all__ = ["claim_counts"]


def claim_counts(claims) -> dict:
    out = {"confirmed": 0, "refuted": 0, "typo": 0, "undetermined": 0, "unreadable": 0}
    for c in claims or ():
        if not isinstance(c, dict):
            continue
        v = c.get("verdict") or "undetermined"
        key = "typo" if v == "refuted" and c.get("typo") else v if v in ("confirmed", "refuted") else "undetermined"
        out[key] += 1
        out["unreadable"] += bool(c.get("unreadable"))
    return out
