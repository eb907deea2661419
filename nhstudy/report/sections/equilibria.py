"""Equilibria and families: points, stability intervals, located changes, the stability chart."""
from __future__ import annotations

import math

from ..fmt import at_roundoff, human, is_number
from ..svgplot import STABILITY_COLORS, Chart
from .common import Context, MAX_POINTS_SHOWN, _dict, _list, formula, symbol


def section_equilibria(ctx: Context) -> dict | None:
    eq = _dict(ctx.results.get("equilibria"))
    if not eq:
        return None
    blocks, tiny = [], False
    for name, rec in eq.items():
        rec = _dict(rec)
        family = _dict(rec.get("family")) or None
        points = [p for p in _list(rec.get("points")) if isinstance(p, dict)]
        solved = [p for p in points if _solved(p)]
        failed = [p for p in points if not _solved(p)]
        branches = []
        for p in points:
            b = p.get("branch", 0)
            if b not in branches:
                branches.append(b)
        multi = len(branches) > 1
        rows = [_point_row(p, multi) for p in points]
        tiny = tiny or any(e["rounded"] for r in rows for e in r["eigenvalues"])
        fam_name = (family or {}).get("name") or "family"
        ends = _merge_ends([str(e.get("reason")) for e in _list(rec.get("ends"))
                            if isinstance(e, dict) and e.get("reason")])
        if rec.get("end_reason"):
            ends.insert(0, str(rec["end_reason"]))
        _said_once(rows, ends)
        block = {
            "name": name, "id": ctx.uid("eqm", name), "kind": human(rec.get("kind") or ""),
            "family": ({"symbol": symbol(fam_name), "name": fam_name,
                        "expr": formula(family.get("expr")) if family.get("expr") else None}
                       if family else None),
            "tolerance": rec.get("tolerance"), "ends": ends, "rule": rec.get("stability_rule") or "",
            "n_points": len(points), "n_solved": len(solved), "multi_branch": multi,
            # points without a solution, grouped by their message (a family may have dozens)
            "failures": [g for g in _group_failures(failed, fam_name)
                         if not any(g["message"] in e or e in g["message"] for e in ends)],
            "intervals": [run for b in branches for run in
                          _stability_runs([p for p in points if p.get("branch", 0) == b],
                                          f"branch {branches.index(b) + 1}" if multi else "")]
                         if family else [],
            "rows": rows, "fold": len(rows) > MAX_POINTS_SHOWN, "pdf_rows": _sample_rows(rows),
            "cards": [_point_card(p) for p in solved] if not family else [],
            "chart": None, "figures": [],
            "changes": [{"at": c.get("at"), "from": c.get("from"), "to": c.get("to"), "between": c.get("between"),
                         "method": c.get("method") or "", "reason": c.get("reason") or "",
                         "width": c.get("width"), "eigenvalue": c.get("eigenvalue")}
                        for c in map(_dict, _list(rec.get("changes")))],
        }
        supplied = any("stability" in str(f.get("title") or "").lower()
                       for f in ctx.figures.get(("equilibria", name), []))
        if family and not supplied and len([p for p in solved if is_number(p.get("family"))]) >= 2:
            unit = (family or {}).get("unit")
            axis = f"{fam_name} ({unit})" if isinstance(unit, str) and unit.strip() else fam_name
            block["chart"] = ctx.chart(_stability_chart(points, axis, rec.get("tolerance")),
                                       f"Stability along the family {fam_name}")
        block["figures"] = ctx.take_figures("equilibria", name)
        blocks.append(block)
    rules = {b["rule"] for b in blocks}
    return {"blocks": blocks, "other_figures": ctx.take_figures("equilibria"), "tiny": tiny,
            "rule": rules.pop() if len(rules) == 1 else ""}


def _said_once(rows: list, ends: list) -> None:
    """A point row whose message repeats the family's end (stated once above the table) keeps only
    what is its own: the disc's 25 rows past the fold each repeated the three-line fold message."""
    for r in rows:
        msg = r.get("message") or ""
        for e in ends:
            head = e.rstrip(".")
            if head and msg.startswith(head):
                tail = msg[len(head):].strip()
                r["message"] = "past the end of the family stated above" + (f" {tail}" if tail else "")
                break


def _solved(p: dict) -> bool:
    return p.get("status", "ok") not in ("no_solution", "failed")


def _merge_ends(reasons: list) -> list:
    """"… range (2)" and "… range (0.2)" as one line "… range (0.2 and 2)": the same reason at both ends."""
    import re
    out, where = [], {}
    for text in reasons:
        m = re.fullmatch(r"(.*) \(([^()]*)\)(\.?)", text.strip())
        if not m:
            out.append([text, None, ""])
            continue
        key = m.group(1)
        if key in where:
            out[where[key]][1].append(m.group(2))
        else:
            where[key] = len(out)
            out.append([key, [m.group(2)], m.group(3)])
    def order(vals):
        try:
            return sorted(vals, key=float)
        except ValueError:
            return vals
    return [text if vals is None else f"{text} ({' and '.join(order(vals))}){dot}" for text, vals, dot in out]


def _group_failures(failed: list, fam_name: str) -> list[dict]:
    groups: dict[str, list] = {}
    for p in failed:
        msg = str(p.get("message") or p.get("reason") or "no solution was found")
        groups.setdefault(msg, []).append(p.get("family"))
    out = []
    for msg, fams in groups.items():
        vals = [v for v in fams if is_number(v)]
        out.append({"message": msg, "count": len(fams), "lo": min(vals) if vals else None,
                    "hi": max(vals) if vals else None, "family": fam_name})
    return out


def _point_card(p: dict) -> dict:
    state = [{"symbol": symbol(k), "value": v} for k, v in _dict(p.get("state")).items()]
    omega = [{"name": k, "value": v} for k, v in _dict(p.get("omega")).items()]
    return {"state": state, "omega": omega, "eigenvalues": _eigen_text(p.get("eigenvalues")),
            "max_real": p.get("max_real"), "residual": p.get("residual"), "scale": _scale(p),
            "stability": p.get("stability") or "undetermined",
            "reason": p.get("stability_reason") or ""}


def _sample_rows(rows: list, target: int = 16) -> list:
    """About ``target`` rows: evenly spaced, plus both sides of every change of stability."""
    if len(rows) <= MAX_POINTS_SHOWN:
        return rows
    step = max(1, round(len(rows) / target))
    keep = set(range(0, len(rows), step)) | {len(rows) - 1}
    for i in range(1, len(rows)):
        if rows[i]["stability"] != rows[i - 1]["stability"]:
            keep |= {i - 1, i}
    return [rows[i] for i in sorted(keep)]


def _point_row(p: dict, multi_branch: bool = False) -> dict:
    ok = _solved(p)
    return {"family": p.get("family"), "status": "ok" if ok else "no_solution",
            "branch": (p.get("branch", 0) + 1 if isinstance(p.get("branch", 0), int) else p.get("branch"))
            if multi_branch else None,
            "message": p.get("message") or p.get("reason") or "", "state": _dict(p.get("state")),
            "residual": p.get("residual"), "scale": _scale(p), "eigenvalues": _eigen_text(p.get("eigenvalues")),
            "max_real": _max_real_shown(p.get("max_real"), p.get("eigenvalues")),
            "stability": (p.get("stability") or "undetermined") if ok else "no_solution"}


def _scale(p: dict) -> float:
    """The size a point's residual is roundoff against: its record's Jacobian scale (at least 1)."""
    return p["scale"] if is_number(p.get("scale")) else 1.0


def _max_real_shown(value, eigs):
    """max Re λ with the eigenvalue column's round-off rule: 7e-300 beside eigenvalues "0, 0" is 0."""
    if not is_number(value):
        return value
    scale = max([1.0] + [abs(float(e[1])) for e in _list(eigs)
                         if isinstance(e, (list, tuple)) and len(e) == 2 and is_number(e[1])])
    return 0.0 if at_roundoff(value, scale) else value


def _eigen_text(eigs) -> list:
    """Eigenvalues as {re, im, pm, rounded}; conjugate pairs merged into one re ± im i."""
    pairs = []
    for e in _list(eigs):
        if isinstance(e, (list, tuple)) and len(e) == 2 and all(is_number(x) for x in e):
            pairs.append((float(e[0]), float(e[1])))
        elif is_number(e):
            pairs.append((float(e), 0.0))
    out, used = [], [False] * len(pairs)
    for i, (re_, im) in enumerate(pairs):
        if used[i]:
            continue
        used[i] = True
        rounded = at_roundoff(re_, im)
        shown = 0.0 if rounded else re_
        pm = False
        if im != 0:
            for j in range(i + 1, len(pairs)):
                if not used[j] and abs(pairs[j][0] - re_) <= 1e-9 * max(1, abs(re_)) and \
                        abs(pairs[j][1] + im) <= 1e-9 * max(1, abs(im)):
                    used[j] = pm = True
                    break
        out.append({"re": shown, "im": abs(im) if pm else im, "pm": pm, "rounded": rounded})
    return out


def _stability_runs(points, branch: str = "") -> list[dict]:
    """Maximal runs of consecutive points with the same stability: the family in intervals."""
    runs = []
    for p in points:
        st = (p.get("stability") or "undetermined") if _solved(p) else "no_solution"
        v = p.get("family")
        if runs and runs[-1]["stability"] == st:
            runs[-1]["values"].append(v)
        else:
            runs.append({"stability": st, "values": [v], "branch": branch})
    for r in runs:
        vals = [v for v in r.pop("values") if is_number(v)]
        r.update(count=len(vals) or 1, lo=min(vals) if vals else None, hi=max(vals) if vals else None)
    return runs


def _stability_chart(points, family_name: str, tolerance=None) -> str:
    """max Re λ against the family parameter (one line per branch) over a strip coloured by stability;
    ``family_name`` labels the axis (with the family's unit)."""
    pts = [p for p in points if is_number(p.get("family"))]
    xs_all = [p["family"] for p in pts]
    x0, x1 = min(xs_all), max(xs_all)
    vals = [p["max_real"] for p in pts if _solved(p) and is_number(p.get("max_real"))
            and math.isfinite(p["max_real"])]
    lo, hi = min(vals + [0.0]), max(vals + [0.0])
    tol = tolerance if is_number(tolerance) and tolerance > 0 else 0.0
    if tol and max(abs(lo), abs(hi)) <= tol:
        lo, hi = -10 * tol, 10 * tol           # round-off only: the points sit on the zero line
    span = (hi - lo) or 1.0
    ch = Chart((x0, x1), (lo - 0.08 * span, hi + 0.25 * span), width=640, height=250,
               xlabel=family_name, ylabel="max Re λ", margin=(16, 18, 64, 70))
    ch.add_hline(0.0)
    branches = []
    for p in pts:
        if p.get("branch", 0) not in branches:
            branches.append(p.get("branch", 0))
    for b in branches:
        line = sorted((p["family"], p["max_real"]) for p in pts if p.get("branch", 0) == b and _solved(p)
                      and is_number(p.get("max_real")))
        if line:
            ch.add_line([x for x, _ in line], [y for _, y in line], color="#777", width=0.9)
    solved = [p for p in pts if _solved(p) and is_number(p.get("max_real"))]
    ch.add_points([p["family"] for p in solved], [p["max_real"] for p in solved],
                  colors=[STABILITY_COLORS.get(p.get("stability") or "undetermined", "#8d8d8d") for p in solved],
                  r=2.6 if len(solved) > 80 else 3.2)
    # the strip: every family value coloured by the best news any branch has there
    rank = {"spectrally_stable": 0, "unstable": 1, "undetermined": 2, "no_solution": 3}
    at: dict = {}
    for p in pts:
        st = (p.get("stability") or "undetermined") if _solved(p) else "no_solution"
        v = p["family"]
        if v not in at or rank.get(st, 2) < rank.get(at[v], 2):
            at[v] = st
    xs = sorted(at)
    cells = []
    for i, v in enumerate(xs):
        left = v if i == 0 else (xs[i - 1] + v) / 2
        right = v if i == len(xs) - 1 else (v + xs[i + 1]) / 2
        cells.append((left, right, at[v]))
    present = []
    for _, _, st in cells:
        if st not in present:
            present.append(st)
    for st in sorted(present, key=lambda s: rank.get(s, 2)):
        ch.add_legend(human(st), STABILITY_COLORS.get(st, "#8d8d8d"))
    svg = ch.svg(aria_label=f"stability along {family_name}")
    strip_top = ch.height - ch.bottom + 22
    rects = []
    for left, right, st in cells:
        X0, X1 = ch.px(left), ch.px(right)
        c = STABILITY_COLORS.get(st, "#8d8d8d")
        edge = ' stroke="#bbb" stroke-width="0.4"' if c == "#ffffff" else f' stroke="{c}" stroke-width="0.4"'
        rects.append(f'<rect x="{X0:.1f}" y="{strip_top}" width="{max(X1 - X0, 1.0):.1f}" height="9" '
                     f'fill="{c}"{edge}/>')
    svg = svg.replace(f'y="{ch.height - 8}" text-anchor="middle">', f'y="{ch.height - 6}" text-anchor="middle">')
    return svg.replace("</svg>", "".join(rects) + "</svg>")
