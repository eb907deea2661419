"""Checks a study adds from its system and claims: ``symmetry:<name>`` for each declared symmetry
(``nhstudy.checks.symmetry``) and ``claim:<name>`` for each must_hold claim that failed
(``nhstudy.claims.claims_failed``: one rule, in one place)."""
from __future__ import annotations

from ..input.expr import to_text

__all__ = ["claim_checks", "symmetries_record", "symmetry_checks"]


def claim_checks(claims) -> list:
    """A failed check per must_hold claim that failed; the rule is the claims package's (claims_failed)."""
    from ..claims import claims_failed
    if not claims_failed(claims):
        return []
    return [{"name": f"claim:{c.get('name')}", "passed": False, "status": "failed",
             "measured": c.get("measured"), "limit": None,
             "detail": f"must_hold claim is {c.get('verdict')}: {c.get('detail', '')}"}
            for c in claims if claims_failed([c])]


def symmetries_record(study) -> dict:
    """``symmetry_records`` at the study's parameter values, each symmetry record extended by
    ``used_by`` (the study's equilibria entries that reduce by it) and ``asserted``.

    The system file asserts each declared symmetry at its own parameter values.  A symmetry that
    fails at the study's values is asserted (a failed check) when it also fails at the system
    file's values, or when an equilibria entry of the study uses it; otherwise the study has only
    moved a parameter off the values where the symmetry holds (the knife edge's x-translation on an
    inclined plane), which is recorded, not failed."""
    from ..input.model import load_system
    from .symmetry import check_symmetry, symmetry_records
    model = study.model
    out = symmetry_records(model, model.parameter_values)
    used: dict = {}
    for entry in study.equilibria or []:
        if isinstance(entry, dict):
            for s in entry.get("symmetries") or []:
                used.setdefault(str(s), []).append(str(entry.get("name")))
    defaults = None
    generators = {s.name: s.generator for s in model.symmetries}
    for name, rec in out["invariants"].items():
        rec["expr"] = to_text(model.invariants[name])
    for name, rec in out["symmetries"].items():
        rec["generator"] = {c: to_text(v) for c, v in generators[name].items()}
        rec["used_by"] = used.get(name, [])
        rec["asserted"] = True
        if not rec["verified"] and not rec["used_by"] and study.parameters:
            if defaults is None:
                defaults = load_system(study.system_path).parameter_values
            at_file = check_symmetry(model, name, defaults)
            if at_file["verified"]:
                rec["asserted"] = False
                rec["note"] = ("a symmetry at the system file's values "
                               f"({', '.join(f'{k} = {defaults[k]:g}' for k in sorted(study.parameters))}), "
                               "not at the study's; no equilibria of this study use it")
    return out


def symmetry_checks(records) -> list:
    """A check ``symmetry:<name>`` per declared symmetry (see :func:`symmetries_record` for when a
    symmetry that does not hold is a failure)."""
    out = []
    for name, rec in (records or {}).get("symmetries", {}).items():
        if rec.get("verified"):
            out.append({"name": f"symmetry:{name}", "passed": True, "status": "passed", "measured": None,
                        "limit": None, "detail": rec.get("detail", "")})
        elif rec.get("asserted", True):
            used = f"; used by {', '.join(rec['used_by'])}" if rec.get("used_by") else ""
            out.append({"name": f"symmetry:{name}", "passed": False, "status": "failed", "measured": None,
                        "limit": None, "detail": rec.get("detail", "") + used})
        else:
            out.append({"name": f"symmetry:{name}", "passed": None, "status": "not_applicable",
                        "measured": None, "limit": None, "note": f"{rec['note']} ({rec.get('detail', '')})"})
    return out
