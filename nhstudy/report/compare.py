"""Regression against a baseline: compare two results records.

    comp = compare_results(old, new)
    comp.regressed      # True: a changed verdict, a check that now fails, a figure moved too far
    comp.to_record()    # → results["comparison"] (the report's "changes against the baseline")
    comp.to_text()      # → the terminal table of ``nhstudy compare``

Tolerances (module constants, also written into every record):

* Drift-like figures (smaller is better: energy and constraint drift, solution errors,
  formulation disagreement) regress only when the new value is worse by more than
  ``DRIFT_FACTOR`` (10×) *and* above ``DRIFT_FLOOR`` (1e-12) in absolute terms: round-off at the
  1e-15 level can vary by orders of magnitude between machines without meaning anything. They
  count as improved under the mirrored rule and are otherwise not listed.
* Eigenvalues are matched point by point (by family value, or by position for a single
  equilibrium) and eigenvalue by eigenvalue (nearest pairs); one moved when
  ``|λ_new − λ_old| > atol + EIG_RTOL·|λ_old|`` with ``atol = max(EIG_ATOL, tolerance of the
  family in either record)`` and ``EIG_RTOL = 1e-6``. A moved eigenvalue, a changed stability,
  a point that no longer solves or a changed number of eigenvalues is a regression.
* Verdicts and pass/fail are compared exactly: any changed claim verdict, and any check that
  fails now and did not before (including a new check that fails), is a regression.
  Added or removed checks, claims, simulations … are listed but are not regressions.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from .fmt import is_number

__all__ = ["Change", "Comparison", "compare_results",
           "DRIFT_FACTOR", "DRIFT_FLOOR", "EIG_RTOL", "EIG_ATOL", "FAMILY_MATCH"]

DRIFT_FACTOR = 10.0
DRIFT_FLOOR = 1e-12
EIG_RTOL = 1e-6
EIG_ATOL = 1e-8
FAMILY_MATCH = 1e-9          # relative tolerance for "the same family value"

REGRESSED, IMPROVED, CHANGED, ADDED, REMOVED = "regressed", "improved", "changed", "added", "removed"


@dataclass(frozen=True)
class Change:
    area: str            # check | claim | simulation | solution | formulation | equilibrium | overall
    item: str            # the name in the records
    quantity: str        # what was compared: passed, verdict, energy_drift, eigenvalues …
    old: Any
    new: Any
    status: str          # regressed | improved | changed | added | removed
    note: str = ""

    def to_record(self) -> dict:
        return {"area": self.area, "item": self.item, "quantity": self.quantity,
                "old": _jsonable(self.old), "new": _jsonable(self.new), "status": self.status,
                "note": self.note}


@dataclass
class Comparison:
    baseline: dict = field(default_factory=dict)   # {"title", "path", "nhstudy_version", "sha256"}
    changes: list[Change] = field(default_factory=list)
    compared: int = 0                              # figures and verdicts looked at

    @property
    def regressed(self) -> bool:
        return any(c.status == REGRESSED for c in self.changes)

    def counts(self) -> dict:
        out: dict[str, int] = {}
        for c in self.changes:
            out[c.status] = out.get(c.status, 0) + 1
        return out

    def to_record(self) -> dict:
        return {"baseline": dict(self.baseline), "regressed": self.regressed,
                "compared": self.compared, "counts": self.counts(),
                "tolerances": tolerances(),
                "changes": [c.to_record() for c in self.changes]}

    def to_text(self) -> str:
        lines = []
        b = self.baseline
        what = " ".join(x for x in (f"“{b['title']}”" if b.get("title") else "",
                                    b.get("path") or "",
                                    f"(nhstudy {b['nhstudy_version']})" if b.get("nhstudy_version") else "")
                        if x)
        lines.append(f"Comparison against the baseline {what}".rstrip())
        if not self.changes:
            lines.append(f"No changes beyond the tolerances ({self.compared} figures and verdicts compared).")
            lines.append("Result: not regressed")
            return "\n".join(lines)
        header = ("area", "item", "quantity", "baseline", "now", "change")
        rows = [(c.area, c.item, c.quantity, _short(c.old), _short(c.new),
                 c.status.upper() if c.status == REGRESSED else c.status) for c in self.changes]
        caps = (12, 48, 20, 24, 24, 10)
        widths = [min(max(len(r[i]) for r in rows + [header]), caps[i]) for i in range(len(header))]
        fmt = "  ".join("{:<%d}" % w for w in widths)
        lines.append(fmt.format(*header).rstrip())
        lines.append("  ".join("-" * w for w in widths))
        for c, r in zip(self.changes, rows):
            lines.append(fmt.format(*(_clip(x, w) for x, w in zip(r, widths))).rstrip())
            if c.note:
                lines.append(" " * (widths[0] + 2) + c.note)
        n = self.counts()
        summary = ", ".join(f"{v} {k}" for k, v in sorted(n.items()))
        lines.append("")
        lines.append(f"Result: {'REGRESSED' if self.regressed else 'not regressed'} ({summary}; "
                     f"{self.compared} figures and verdicts compared)")
        return "\n".join(lines)


def tolerances() -> dict:
    return {"drift_factor": DRIFT_FACTOR, "drift_floor": DRIFT_FLOOR,
            "eigenvalue_rtol": EIG_RTOL, "eigenvalue_atol": EIG_ATOL}


# ------------------------------------------------------------------ comparison

def compare_results(old: dict, new: dict, *, baseline_path: str | None = None) -> Comparison:
    """Compare the current results ``new`` against the baseline ``old`` (read from ``baseline_path``)."""
    old = old if isinstance(old, dict) else {}
    new = new if isinstance(new, dict) else {}
    study = _d(old.get("study"))
    comp = Comparison(baseline={k: v for k, v in (("title", study.get("title")),
                                                  ("path", baseline_path),
                                                  ("study", study.get("file")),
                                                  ("sha256", study.get("sha256")),
                                                  ("nhstudy_version", old.get("nhstudy_version")))
                                if v})
    for fn in (_overall, _checks, _claims, _formulations, _simulations, _solutions, _equilibria):
        fn(comp, old, new)
    return comp


def _overall(comp, old, new):
    a, b = old.get("passed"), new.get("passed")
    if isinstance(a, bool) and isinstance(b, bool):
        comp.compared += 1
        if a and not b:
            comp.changes.append(Change("overall", "study", "passed", a, b, REGRESSED))
        elif b and not a:
            comp.changes.append(Change("overall", "study", "passed", a, b, IMPROVED))


def _checks(comp, old, new):
    a, b = _by_name(old.get("checks")), _by_name(new.get("checks"))
    for name in _union(a, b):
        x, y = a.get(name), b.get(name)
        if y is None:
            comp.changes.append(Change("check", name, "passed", x.get("passed"), None, REMOVED))
            continue
        comp.compared += 1
        if x is None:
            failing = y.get("passed") is False
            comp.changes.append(Change("check", name, "passed", None, y.get("passed"),
                                       REGRESSED if failing else ADDED,
                                       "a new check that fails" if failing else ""))
            continue
        was, now = x.get("passed"), y.get("passed")
        if was is not False and now is False:
            comp.changes.append(Change("check", name, "passed", was, now, REGRESSED,
                                       _measured_note(x, y)))
        elif was is False and now is True:
            comp.changes.append(Change("check", name, "passed", was, now, IMPROVED, _measured_note(x, y)))


def _measured_note(x, y) -> str:
    if is_number(x.get("measured")) and is_number(y.get("measured")):
        return f"measured {_short(x['measured'])} → {_short(y['measured'])} (limit {_short(y.get('limit'))})"
    return ""


def _claims(comp, old, new):
    for name, x, y in _paired(comp, old, new, "claims", "claim", "verdict", index=_by_name):
        comp.compared += 1
        if x.get("verdict") != y.get("verdict"):
            comp.changes.append(Change("claim", name, "verdict", x.get("verdict"), y.get("verdict"),
                                       REGRESSED, "the verdict changed"))
        elif "typo" in x and "typo" in y and bool(x["typo"]) != bool(y["typo"]):
            comp.changes.append(Change("claim", name, "typo", bool(x["typo"]), bool(y["typo"]), REGRESSED,
                                       "the repair that confirms it "
                                       + ("now holds" if y["typo"] else "no longer holds")))
        rx = (x.get("reading") or {}).get("verdict") if isinstance(x.get("reading"), dict) else None
        ry = (y.get("reading") or {}).get("verdict") if isinstance(y.get("reading"), dict) else None
        if x.get("unreadable") and y.get("unreadable") and rx != ry:
            comp.changes.append(Change("claim", name, "reading", rx, ry, REGRESSED,
                                       "the verdict of its reading changed"))


def _small_is_good(comp, area, item, quantity, was, now):
    """Drift-like figures: regressed when worse by > DRIFT_FACTOR and above DRIFT_FLOOR."""
    if was is None and now is None:
        return
    comp.compared += 1
    if is_number(was) and not is_number(now):
        comp.changes.append(Change(area, item, quantity, was, now, REGRESSED, "no longer measured"))
        return
    if not is_number(was):
        if is_number(now):
            comp.changes.append(Change(area, item, quantity, was, now, ADDED))
        return
    a, b = abs(was), abs(now)
    if math.isnan(b) and not math.isnan(a):
        comp.changes.append(Change(area, item, quantity, was, now, REGRESSED, "now NaN"))
    elif math.isnan(a):
        if not math.isnan(b):
            comp.changes.append(Change(area, item, quantity, was, now, IMPROVED, "was NaN"))
    elif b > DRIFT_FACTOR * a and b > DRIFT_FLOOR:
        comp.changes.append(Change(area, item, quantity, was, now, REGRESSED, _factor(a, b, "worse")))
    elif a > DRIFT_FACTOR * b and a > DRIFT_FLOOR:
        comp.changes.append(Change(area, item, quantity, was, now, IMPROVED, _factor(b, a, "better")))


def _factor(lo, hi, word) -> str:
    if lo == 0:
        return f"{word} (from 0)" if word == "worse" else f"{word} (now 0)"
    return f"{hi / lo:.3g}× {word}"


def _status_change(comp, area, item, x, y):
    a, b = x.get("status"), y.get("status")
    if a is None and b is None:
        return
    comp.compared += 1
    if a != b:
        if a == "ok":
            status = REGRESSED
        elif b == "ok":
            status = IMPROVED
        else:
            status = CHANGED
        comp.changes.append(Change(area, item, "status", a, b, status, y.get("message") or ""))


def _paired(comp, old, new, key, area, quantity, value=None, index=None):
    """(name, old entry, new entry) for each name in both ``old[key]`` and ``new[key]``; a name in
    only one of them is recorded as REMOVED or ADDED with ``value(entry)`` (default: ``entry[quantity]``)."""
    value = value or (lambda r: r.get(quantity))
    index = index or _d          # how old[key] becomes {name: entry}: a mapping, or a list by name
    a, b = index(old.get(key)), index(new.get(key))
    for name in _union(a, b):
        x, y = _d(a.get(name)), _d(b.get(name))
        if name not in b:
            comp.changes.append(Change(area, name, quantity, value(x), None, REMOVED))
        elif name not in a:
            comp.changes.append(Change(area, name, quantity, None, value(y), ADDED))
        else:
            yield name, x, y


def _formulations(comp, old, new):
    for name, x, y in _paired(comp, old, new, "formulations", "formulation", "status"):
        _status_change(comp, "formulation", name, x, y)
        _small_is_good(comp, "formulation", name, "max_disagreement",
                       x.get("max_disagreement"), y.get("max_disagreement"))


def _simulations(comp, old, new):
    for name, x, y in _paired(comp, old, new, "simulations", "simulation", "status"):
        _status_change(comp, "simulation", name, x, y)
        for q in ("energy_drift", "constraint_drift"):
            _small_is_good(comp, "simulation", name, q, x.get(q), y.get(q))


def _solutions(comp, old, new):
    for name, x, y in _paired(comp, old, new, "solutions", "solution", "max_error"):
        r0, r1 = x.get("symbolic_residual"), y.get("symbolic_residual")
        if r0 is not None or r1 is not None:
            comp.compared += 1
            zero0, zero1 = _is_zero(r0), _is_zero(r1)
            if r0 != r1:
                status = REGRESSED if zero0 and not zero1 else IMPROVED if zero1 and not zero0 else CHANGED
                comp.changes.append(Change("solution", name, "symbolic_residual", r0, r1, status))
        _small_is_good(comp, "solution", name, "max_error", x.get("max_error"), y.get("max_error"))


def _is_zero(s) -> bool:
    return isinstance(s, str) and s.strip() in ("0", "0.0")


# ------------------------------------------------------------------ equilibria

def _equilibria(comp, old, new):
    for name, x, y in _paired(comp, old, new, "equilibria", "equilibrium", "points",
                              value=lambda r: len(_l(r.get("points")))):
        _compare_family(comp, name, x, y)


def _solved(p) -> bool:
    return isinstance(p, dict) and p.get("status", "ok") not in ("no_solution", "failed")


def _match_points(xs: list, ys: list, by_family: bool):
    """Pairs (old point, new point, label) and the unmatched points of each side."""
    if not by_family:
        n = min(len(xs), len(ys))
        return ([(xs[i], ys[i], f"point {i + 1}" if max(len(xs), len(ys)) > 1 else "") for i in range(n)],
                xs[n:], ys[n:])
    pairs, used = [], set()
    rest_old = []
    multi = len({p.get("branch", 0) for p in xs + ys}) > 1
    for p in xs:
        f = p.get("family")
        hit = None
        for j, q in enumerate(ys):
            g = q.get("family")
            if j not in used and is_number(f) and is_number(g) and p.get("branch", 0) == q.get("branch", 0) \
                    and abs(f - g) <= FAMILY_MATCH * max(1.0, abs(f)):
                hit = j
                break
        if hit is None:
            rest_old.append(p)
        else:
            used.add(hit)
            b = p.get("branch", 0)
            pairs.append((p, ys[hit], f"at {_short(f)}" + (f" (branch {b + 1 if isinstance(b, int) else b})"
                                                              if multi else "")))
    return pairs, rest_old, [q for j, q in enumerate(ys) if j not in used]


def _compare_family(comp, name, x, y):
    tol = max([EIG_ATOL] + [t for t in (x.get("tolerance"), y.get("tolerance")) if is_number(t) and t > 0])
    xs = [p for p in _l(x.get("points")) if isinstance(p, dict)]
    ys = [p for p in _l(y.get("points")) if isinstance(p, dict)]
    by_family = any(is_number(p.get("family")) for p in xs + ys)
    pairs, gone, extra = _match_points(xs, ys, by_family)
    fam = _d(y.get("family")).get("name") or _d(x.get("family")).get("name") or ""
    def label(where: str) -> str:           # "at 0.5" → "v = 0.5"
        return f"{fam or 'family'} = {where[3:]}" if where.startswith("at ") else where

    lost, gained, moved, stab, dims = [], [], [], [], []
    worst = None            # (ratio, old λ, new λ, where)
    for p, q, where in pairs:
        comp.compared += 1
        if _solved(p) and not _solved(q):
            lost.append(label(where))
            continue
        if _solved(q) and not _solved(p):
            gained.append(label(where))
            continue
        if not _solved(p):
            continue
        if p.get("stability") != q.get("stability"):
            stab.append((label(where), p.get("stability"), q.get("stability")))
        ea, eb = _eigs(p.get("eigenvalues")), _eigs(q.get("eigenvalues"))
        if len(ea) != len(eb):
            dims.append((label(where), len(ea), len(eb)))
            continue
        for la, lb in _pair_eigs(ea, eb):
            allowed = tol + EIG_RTOL * abs(la)
            d = abs(la - lb)
            if d > allowed:
                ratio = d / allowed
                moved.append(label(where))
                if worst is None or ratio > worst[0]:
                    worst = (ratio, la, lb, label(where), d)
                break
    solved_gone = [p for p in gone if _solved(p)]
    if solved_gone:
        lost += [label(f"at {_short(p.get('family'))}") if by_family else "a point" for p in solved_gone]
    n = len(pairs)
    if lost:
        comp.changes.append(Change("equilibrium", name, "solved points", len(xs) - len(solved_gone),
                                   None, REGRESSED, f"no longer solved: {_list(lost)}"))
    if gained:
        comp.changes.append(Change("equilibrium", name, "solved points", None, None, IMPROVED,
                                   f"now solved: {_list(gained)}"))
    if stab:
        where, s0, s1 = stab[0]
        comp.changes.append(Change("equilibrium", name, "stability", s0, s1, REGRESSED,
                                   f"changed at {len(stab)} of {n} points: {_list([s[0] for s in stab])}"))
    if dims:
        where, d0, d1 = dims[0]
        comp.changes.append(Change("equilibrium", name, "eigenvalue count", d0, d1, REGRESSED,
                                   f"at {_list([d[0] for d in dims])}"))
    if worst:
        ratio, la, lb, where, d = worst
        comp.changes.append(Change("equilibrium", name, "eigenvalues", [la.real, la.imag], [lb.real, lb.imag],
                                   REGRESSED,
                                   f"moved beyond tolerance at {len(moved)} of {n} points; largest move "
                                   f"{_short(d)}" + (f" at {where}" if where else "") + f" (tolerance {_short(tol)} + "
                                   f"{EIG_RTOL:g}·|λ|)"))
    new_solved = [q for q in extra if _solved(q)]
    if new_solved:
        comp.changes.append(Change("equilibrium", name, "points", len(xs), len(ys), ADDED,
                                   f"{len(new_solved)} new point(s)"))


def _eigs(v) -> list[complex]:
    out = []
    for e in _l(v):
        if isinstance(e, (list, tuple)) and len(e) == 2 and is_number(e[0]) and is_number(e[1]):
            out.append(complex(e[0], e[1]))
        elif is_number(e):
            out.append(complex(e, 0))
    return out


def _pair_eigs(a: list[complex], b: list[complex]):
    """Nearest pairs, globally smallest distance first (small spectra; O(n³) is fine)."""
    left, right = list(range(len(a))), list(range(len(b)))
    pairs = []
    while left and right:
        i, j = min(((i, j) for i in left for j in right), key=lambda ij: abs(a[ij[0]] - b[ij[1]]))
        pairs.append((a[i], b[j]))
        left.remove(i)
        right.remove(j)
    return pairs


# ------------------------------------------------------------------ small helpers

def _d(v) -> dict:
    return v if isinstance(v, dict) else {}


def _l(v) -> list:
    return v if isinstance(v, list) else []


def _by_name(items) -> dict:
    out = {}
    for it in _l(items):
        if isinstance(it, dict) and it.get("name") is not None:
            out[str(it["name"])] = it
    return out


def _union(a: dict, b: dict) -> list:
    return list(a) + [k for k in b if k not in a]


def _list(items, n: int = 4) -> str:
    items = [str(i) for i in items]
    return ", ".join(items[:n]) + (f" and {len(items) - n} more" if len(items) > n else "")


def _short(v) -> str:
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if is_number(v):
        return f"{v:.4g}"
    if isinstance(v, (list, tuple)) and len(v) == 2 and all(is_number(x) for x in v):
        re_, im = v
        return f"{re_:.4g}" if im == 0 else f"{re_:.4g}{'+' if im >= 0 else '-'}{abs(im):.4g}i"
    return str(v)


def _clip(s: str, w: int) -> str:
    return s if len(s) <= w else s[:w - 1] + "…"


def _jsonable(v):
    if isinstance(v, complex):
        return [v.real, v.imag]
    if isinstance(v, float) and not math.isfinite(v):
        return None if math.isnan(v) else ("inf" if v > 0 else "-inf")
    return v
