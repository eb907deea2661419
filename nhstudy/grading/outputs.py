"""What `nhstudy grade` writes, from the students' records, and the pages of the grading stage (the
feedback page, the handout) through the report's templates, stylesheets and typesetters: MathML in
the HTML (renders offline), SVG formulas in the PDF. Records go in and view models come out:
mathematics as LaTeX (the renderer typesets it), everything else as plain strings (the templates
escape them). A graded question is also written as plain text, for Gradescope's ``output``, JUnit
failure messages and the terminal: the same words as the HTML feedback, with formulas in the input
language.

    DIR/<student>/feedback.html    the feedback page (html)
    DIR/<student>/grade.json       nhstudy's own record of the grading (json)
    DIR/<student>/results.json     Gradescope's autograder format (gradescope):
                                   {"score", "output", "tests": [{"name", "score", "max_score", "output"}]}
    DIR/grades.csv                 the gradebook: student, one column per question, total (csv)
    DIR/grades-canvas.csv          the gradebook with a "Points Possible" row under the header (canvas)
    DIR/junit.xml                  one <testsuite> per student, one <testcase> per question (junit)
    DIR/class.json, DIR/class.html the class report: histogram, per-question mean and full marks, the
                                   most common slips, the flagged submissions (class)

Every file is written atomically and deterministically: no dates, no times, keys in a fixed order.
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path
from xml.sax.saxutils import escape, quoteattr

from markupsafe import Markup

from ..core.resources import resource_dir
from ..report.html import environment
from ..report.mathml import latex_to_mathml
from ..report.texexpr import TexError, expr_to_latex, name_to_latex
from .assignment import paragraphs, plain, segments

__all__ = ["parts_text", "question_text", "VERDICT_WORDS", "points_text", "render_page", "write_pdf",
           "write_text", "feedback_view", "math_of", "parts_view", "answer_view", "VERDICT_CLASS",
           "parameter_rows", "FORMATS", "DEFAULT_FORMATS", "write_outputs", "gradebook_csv",
           "gradescope_json", "junit_xml", "feedback_html", "write_class_report", "canvas_csv"]


VERDICT_WORDS = {"correct": "Correct", "partially_correct": "Partially correct", "incorrect": "Incorrect",
                 "invalid": "Not graded: the answer could not be read", "missing": "No answer",
                 "undetermined": "Not decided: flagged for a person to check"}


def points_text(v) -> str:
    f = float(v)
    return str(int(f)) if f == int(f) else f"{f:.2f}".rstrip("0")


def parts_text(parts) -> str:
    out = []
    for p in parts or []:
        if isinstance(p, str):
            out.append(p)
        elif "expr" in p:
            out.append(p["expr"])
        elif "eq" in p:
            out.append(f"{p['eq'][0]} = {p['eq'][1]}")
    return "".join(out)


def question_text(q: dict) -> str:
    lines = [f"{VERDICT_WORDS.get(q['verdict'], q['verdict'])} ({points_text(q['points'])}/"
             f"{points_text(q['max_points'])} points)."]
    if q.get("equivalence"):
        lines.append(parts_text(q["equivalence"]))
    for n in q.get("notes") or []:
        lines.append(parts_text(n))
    for d in q.get("diagnoses") or []:
        lines.append("- " + parts_text(d["parts"]))
    for m in q.get("messages") or []:
        lines.append(m)
    if q.get("review"):
        lines.append(f"Flagged for a person: {q['review']}.")
    if q.get("hint"):
        lines.append("Hint: " + plain(q["hint"]))
    if q.get("reference") is not None:
        ref = q["reference"]
        lines.append("Derived answer: " + (", ".join(f"{k}: {v}" for k, v in ref.items()) if isinstance(ref, dict)
                                           else str(ref)))
    return "\n".join(lines)


def _css(pdf: bool) -> Markup:
    folder = resource_dir("templates")
    names = ["report.css", "grading.css"] + (["pdf.css", "grading-pdf.css"] if pdf else [])
    return Markup("\n".join((folder / n).read_text(encoding="utf-8") for n in names))


def render_page(template: str, view: dict, *, pdf: bool = False) -> str:
    if pdf:
        from ..report.pdf import latex_to_svg_img as math
    else:
        math = latex_to_mathml
    env = environment()
    return env.get_template(template).render(math=lambda latex, display=False: math(latex, bool(display)),
                                             css=_css(pdf), pdf=pdf, **view)


def write_text(path: Path, text: str) -> Path:
    """Write atomically: a reader never sees half a file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)
    return path


def write_pdf(template: str, view: dict, path: Path) -> Path:
    """The page as a PDF (WeasyPrint; raises report.pdf.PDFUnavailable when it is not installed)."""
    from ..report.pdf import html_to_pdf
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return html_to_pdf(render_page(template, view, pdf=True), path.parent, path)


VERDICT_CLASS = {"correct": "good", "partially_correct": "info", "incorrect": "bad", "invalid": "bad",
                 "missing": "neutral", "undetermined": "neutral"}


def math_of(text) -> dict:
    """{"latex", "text"}: an input-language expression, typeset when possible."""
    try:
        return {"latex": expr_to_latex(text), "text": str(text)}
    except TexError:
        return {"latex": None, "text": str(text)}


def _name(n: str) -> str | None:
    try:
        return name_to_latex(n)
    except TexError:
        return None


def parts_view(parts) -> list:
    out = []
    for p in parts or []:
        if isinstance(p, str):
            out.append({"kind": "text", "text": p, "latex": None})
        elif "expr" in p:
            out.append({"kind": "math", **math_of(p["expr"])})
        elif "eq" in p:
            lhs, rhs = math_of(p["eq"][0]), math_of(p["eq"][1])
            both = lhs["latex"] and rhs["latex"]
            out.append({"kind": "math", "latex": f"{lhs['latex']} = {rhs['latex']}" if both else None,
                        "text": f"{p['eq'][0]} = {p['eq'][1]}"})
    return out


def _label(key: str, kind: str) -> dict:
    if kind == "constraint":
        return {"latex": r"\lambda_{\mathrm{" + key.replace("_", r"\_") + "}}", "text": f"lambda ({key})"}
    if kind == "trajectory":
        lat = _name(key)
        return {"latex": f"{lat}(t)" if lat else None, "text": f"{key}(t)"}
    lat = _name(key)
    return {"latex": lat, "text": key}


def answer_view(ans) -> dict | None:
    if ans is None:
        return None
    k = ans["kind"]
    if k == "matrix":
        text = "[" + ", ".join("[" + ", ".join(r) + "]" for r in ans["rows"]) + "]"
        return {"kind": "math", **math_of(text)}
    if k == "vector" and ans.get("label") == "coordinate":     # a vector in coordinate order: a column
        return {"kind": "math", **math_of("[" + ", ".join(t for _, t in ans["items"]) + "]")}
    if k == "vector":
        return {"kind": "items", "items": [{"label": _label(key, ans.get("label", "")), **math_of(t)}
                                           for key, t in ans["items"]]}
    if k == "expr":
        return {"kind": "math", **math_of(ans["text"])}
    return {"kind": "text", "latex": None, "text": ans["text"]}


def reference_view(ref, q) -> dict | None:
    if ref is None:
        return None
    if isinstance(ref, dict):
        if q.shape.keyword == "coordinate" and q.shape.kind == "vector":
            return {"kind": "math", **math_of("[" + ", ".join(ref[k] for k in q.shape.keys) + "]")}
        kind = q.shape.keyword if q.shape.kind == "vector" else "trajectory"
        return {"kind": "items", "items": [{"label": _label(k, kind), **math_of(v)} for k, v in ref.items()]}
    if q.kind in ("value", "stability", "holonomic", "choice"):
        return {"kind": "text", "latex": None, "text": str(ref)}
    return {"kind": "math", **math_of(ref)}


def _grid(q, entries):
    if not entries or all(e["right"] for e in entries):
        return None
    if q.shape.kind == "matrix":
        cols = q.shape.cols
        return {"kind": "matrix", "rows": [[e["right"] for e in entries[i:i + cols]]
                                           for i in range(0, len(entries), cols)]}
    return {"kind": "list", "items": [{"label": _label(e["key"], q.shape.keyword), "right": e["right"]}
                                      for e in entries]}


def parameter_rows(model, values: dict, varied=()) -> list:
    rows = []
    for p in model.parameters:
        v = values.get(p.name, p.value)
        rows.append({"name": {"latex": _name(p.name), "text": p.name}, "value": f"{float(v):g}",
                     "description": p.description or "", "unit": p.unit or "",
                     "varied": p.name in varied})
    return rows


def feedback_view(record: dict, assignment) -> dict:
    by_id = {q.id: q for q in assignment.questions}
    questions = []
    for i, rq in enumerate(record["questions"]):
        q = by_id[rq["id"]]
        questions.append({
            "number": i + 1, "id": rq["id"], "prompt": paragraphs(rq["prompt"]),
            "points": points_text(rq["points"]), "max_points": points_text(rq["max_points"]),
            "verdict": rq["verdict"], "verdict_text": VERDICT_WORDS.get(rq["verdict"], rq["verdict"]),
            "verdict_class": VERDICT_CLASS.get(rq["verdict"], "neutral"),
            "answer": answer_view(rq["answer"]), "equivalence": parts_view(rq["equivalence"]),
            "notes": [parts_view(n) for n in rq["notes"]],
            "diagnoses": [{"slip": d["slip"], "parts": parts_view(d["parts"])} for d in rq["diagnoses"]],
            "messages": list(rq["messages"]), "grid": _grid(q, rq.get("entries")), "review": rq.get("review"),
            "hint": segments(rq["hint"]) if rq.get("hint") else None,
            "reference": reference_view(rq.get("reference"), q)})
    counts = {}
    for rq in record["questions"]:
        counts[rq["verdict"]] = counts.get(rq["verdict"], 0) + 1
    model = assignment.model
    return {
        "title": assignment.title, "student": record["student"], "name": record.get("name") or "",
        "system_title": model.title, "score": points_text(record["score"]),
        "max_score": points_text(record["max_score"]),
        "fraction": record["score"] / record["max_score"] if record["max_score"] else 0.0,
        "counts": [{"verdict": v, "text": VERDICT_WORDS[v], "n": counts[v], "class": VERDICT_CLASS[v]}
                   for v in VERDICT_CLASS if v in counts],
        "parameters": parameter_rows(model, record["parameters"], record.get("variant") or {}),
        "problems": list(record.get("problems") or []), "review": list(record.get("review") or []),
        "questions": questions, "version": record["nhstudy_version"],
        # the file's name only: where the grader keeps the class's files is not the student's business
        "submission": Path(record["submission"]["file"]).name,
    }


FORMATS = ("html", "json", "csv", "gradescope", "junit", "class", "canvas")
DEFAULT_FORMATS = ("html", "json", "csv", "gradescope", "class")


def student_facing(record: dict) -> dict:
    """The record as a student may read it (the feedback page, Gradescope's results.json): every
    message names the submission by its file name, not by where the grader keeps the class's files."""
    folder = os.path.dirname(str(record["submission"]["file"]))
    if not folder:
        return record
    prefix = folder.rstrip(os.sep) + os.sep

    def strip(v):
        if isinstance(v, str):
            return v.replace(prefix, "")
        if isinstance(v, dict):
            return {k: strip(x) for k, x in v.items()}
        if isinstance(v, list):
            return [strip(x) for x in v]
        return v
    return strip(record)


def feedback_html(record, assignment) -> str:
    return render_page("grade_feedback.html.j2", feedback_view(student_facing(record), assignment))


def gradescope_json(record) -> str:
    record = student_facing(record)
    tests = []
    for i, q in enumerate(record["questions"]):
        tests.append({"name": q["id"], "number": str(i + 1), "score": q["points"], "max_score": q["max_points"],
                      "status": "passed" if q["points"] >= q["max_points"] else "failed",
                      "output": question_text(q), "visibility": "visible"})
    summary = (f"{record['assignment']['title']}: {points_text(record['score'])} of "
               f"{points_text(record['max_score'])} points for {record['student']}.")
    if record["problems"]:
        summary += "\nProblems with the submission file:\n" + "\n".join(record["problems"])
    out = {"score": record["score"], "output": summary, "visibility": "visible", "tests": tests}
    return json.dumps(out, indent=2, ensure_ascii=False) + "\n"


def gradebook_csv(records, assignment) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["student"] + [q.id for q in assignment.questions] + ["total"])
    for r in records:
        by = {q["id"]: q["points"] for q in r["questions"]}
        w.writerow([r["student"]] + [points_text(by.get(q.id, 0.0)) for q in assignment.questions]
                   + [points_text(r["score"])])
    return buf.getvalue()


def canvas_csv(records, assignment) -> str:
    """grades.csv with a "Points Possible" row under the header, as Canvas's gradebook import reads it."""
    lines = gradebook_csv(records, assignment).splitlines(keepends=True)
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow(["Points Possible"] + [points_text(q.points) for q in assignment.questions]
                                                  + [points_text(assignment.max_points)])
    return lines[0] + buf.getvalue() + "".join(lines[1:])


def junit_xml(records, assignment) -> str:
    lines = ['<?xml version="1.0" encoding="UTF-8"?>']
    total = sum(len(r["questions"]) for r in records)
    failures = sum(1 for r in records for q in r["questions"] if q["points"] < q["max_points"]
                   and q["verdict"] not in ("invalid", "undetermined"))
    errors = sum(1 for r in records for q in r["questions"] if q["verdict"] in ("invalid", "undetermined"))
    lines.append(f"<testsuites name={quoteattr(assignment.title)} tests=\"{total}\" failures=\"{failures}\" "
                 f"errors=\"{errors}\">")
    for r in records:
        qs = r["questions"]
        f = sum(1 for q in qs if q["points"] < q["max_points"] and q["verdict"] not in ("invalid", "undetermined"))
        e = sum(1 for q in qs if q["verdict"] in ("invalid", "undetermined"))
        lines.append(f"  <testsuite name={quoteattr(r['student'])} tests=\"{len(qs)}\" failures=\"{f}\" "
                     f"errors=\"{e}\">")
        lines.append("    <properties>")
        lines.append(f"      <property name=\"score\" value=\"{points_text(r['score'])}\"/>")
        lines.append(f"      <property name=\"max_score\" value=\"{points_text(r['max_score'])}\"/>")
        for k, v in sorted((r.get("variant") or {}).items()):
            lines.append(f"      <property name={quoteattr('parameter ' + k)} value=\"{v:g}\"/>")
        lines.append("    </properties>")
        for q in qs:
            name = quoteattr(q["id"])
            cls = quoteattr(f"{assignment.name}.{r['student']}")
            text = escape(question_text(q))
            head = (f"{VERDICT_WORDS.get(q['verdict'], q['verdict'])}: {points_text(q['points'])}/"
                    f"{points_text(q['max_points'])} points")
            if q["points"] >= q["max_points"]:
                lines.append(f"    <testcase classname={cls} name={name}><system-out>{text}</system-out></testcase>")
            elif q["verdict"] in ("invalid", "undetermined"):
                lines.append(f"    <testcase classname={cls} name={name}><error message={quoteattr(head)}>{text}"
                             f"</error></testcase>")
            else:
                lines.append(f"    <testcase classname={cls} name={name}><failure message={quoteattr(head)}>{text}"
                             f"</failure></testcase>")
        lines.append("  </testsuite>")
    lines.append("</testsuites>")
    return "\n".join(lines) + "\n"


def write_outputs(records, folders, assignment, out_dir: Path, formats) -> list:
    """Write the outputs of the records (``folders``: the output folder name of each record, in the
    same order); returns the paths written, in a fixed order."""
    out_dir = Path(out_dir)
    written = []
    for rec, folder in zip(records, folders):
        d = out_dir / folder
        if "html" in formats:
            written.append(write_text(d / "feedback.html", feedback_html(rec, assignment)))
        if "json" in formats:
            written.append(write_text(d / "grade.json", json.dumps(rec, indent=2, ensure_ascii=False) + "\n"))
        if "gradescope" in formats:
            written.append(write_text(d / "results.json", gradescope_json(rec)))
    if "csv" in formats:
        written.append(write_text(out_dir / "grades.csv", gradebook_csv(records, assignment)))
    if "junit" in formats:
        written.append(write_text(out_dir / "junit.xml", junit_xml(records, assignment)))
    if "canvas" in formats:
        written.append(write_text(out_dir / "grades-canvas.csv", canvas_csv(records, assignment)))
    if "class" in formats:
        written += write_class_report(records, assignment, out_dir)
    return written


def write_class_report(records, assignment, out_dir: Path) -> list:
    """DIR/class.json and DIR/class.html (nhstudy.grading.classreport)."""
    from .classreport import class_summary
    s = class_summary(records, assignment)
    most = max([b["count"] for b in s["histogram"]] + [1])
    from .. import __version__
    page = render_page("grade_class.html.j2", {"s": s, "most": most, "points": points_text, "version": __version__})
    return [write_text(out_dir / "class.json", json.dumps(s, indent=2, ensure_ascii=False) + "\n"),
            write_text(out_dir / "class.html", page)]
