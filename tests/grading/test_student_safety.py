"""What a student (or an assignment, or a results.json) can make nhstudy show or read: issues #20, #27.

* a submission that is a symbolic link, a device, a pipe or a folder is refused without being read,
  so no message quotes a file outside the student's own (a link to a secret file leaks nothing into
  results.json, grade.json or feedback.html), in one file, a class folder and the Gradescope recipe;
* a submission's size is checked before it is read (a sparse 2.5 GB file costs nothing);
* every MathML fragment goes through one allow-list (nhstudy.report.mathml.sanitize_mathml):
  ``\\text{</math><script>…}`` and ``\\href{javascript:…}`` stay text, in handout.html, key.html,
  feedback.html and a report rendered again from a forged results.json;
* assignments that ended in exit 3: ``system: null``, a variant grid of 10^608 values, ``equilibria``
  not a list; now exit 2 with a located message.
"""
from __future__ import annotations

import json
import os
import re
import resource
from html.parser import HTMLParser
from pathlib import Path

import pytest
from click.testing import CliRunner

from nhstudy.cli.commands import main

ROOT = Path(__file__).resolve().parents[2]
CORRECT = ROOT / "tests" / "submissions" / "knife_edge" / "correct.yaml"
SECRET = "SECRET_e3b0c442"
SECRET_TEXT = (f"{SECRET}_root: x\nstudent: s1001\nanswers:\n  mass_matrix: {SECRET}_answer\n"
               f"  energy: [{SECRET}_line\n")


def cli(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


def _secret_file(tmp_path) -> Path:
    outside = tmp_path / "outside"
    outside.mkdir()
    f = outside / "secret.yaml"
    f.write_text(SECRET_TEXT)
    return f


def _outputs(folder: Path) -> dict:
    return {p: p.read_text(encoding="utf-8") for p in folder.rglob("*") if p.is_file()}


def _assert_nothing_leaked(folder: Path):
    texts = _outputs(folder)
    assert texts, f"no outputs in {folder}"
    for p, text in texts.items():
        assert SECRET not in text, f"{p} quotes the file the link points to"


# -- 1. links, devices, sizes ---------------------------------------------------------------------
def test_a_linked_submission_is_refused_and_quotes_nothing_of_its_target(tmp_path):
    link = tmp_path / "submission.yaml"
    link.symlink_to(_secret_file(tmp_path))
    out = tmp_path / "g"
    r = cli("grade", "knife_edge", link, "--out", out, "--format", "html,json,gradescope", "--quiet")
    assert r.exit_code == 0, r.output                    # graded (as zero), like any bad submission
    _assert_nothing_leaked(out)
    results = json.loads((out / "submission" / "results.json").read_text())
    assert results["score"] == 0.0
    assert "is a symbolic link" in results["output"]
    record = json.loads((out / "submission" / "grade.json").read_text())
    assert record["review"] == ["the file is a symbolic link (not followed)"]
    assert "symbolic link" in (out / "submission" / "feedback.html").read_text()
    assert "the file is a symbolic link (not followed)" in r.output


def test_a_class_folder_with_links_grades_the_real_files_and_refuses_the_links(tmp_path):
    secret = _secret_file(tmp_path)
    cls = tmp_path / "class"
    cls.mkdir()
    (cls / "s1001.yaml").write_text(CORRECT.read_text())
    (cls / "evil.yaml").symlink_to(secret)
    (cls / "copy.yaml").symlink_to(cls / "s1001.yaml")      # a link to a classmate's file: refused too
    (cls / "dir.yaml").symlink_to(secret.parent, target_is_directory=True)
    (cls / "elsewhere").symlink_to(secret.parent, target_is_directory=True)   # never descended into
    os.mkfifo(cls / "pipe.yaml")                            # opening it would block: never opened
    out = tmp_path / "g"
    r = cli("grade", "knife_edge", cls, "--out", out, "--format", "html,json,gradescope", "--quiet",
            "--workers", "1")
    assert r.exit_code == 0, r.output
    _assert_nothing_leaked(out)
    records = {json.loads(p.read_text())["submission"]["file"]: json.loads(p.read_text())
               for p in out.glob("*/grade.json")}
    names = {Path(f).name: rec for f, rec in records.items()}
    assert sorted(names) == ["copy.yaml", "dir.yaml", "evil.yaml", "pipe.yaml", "s1001.yaml"]
    assert names["s1001.yaml"]["score"] == 15.0                     # the correct submission, full marks
    for n in ("copy.yaml", "dir.yaml", "evil.yaml"):
        assert names[n]["score"] == 0.0 and names[n]["review"] == ["the file is a symbolic link (not followed)"]
    assert names["pipe.yaml"]["review"] == ["the file is not a regular file"]
    # the feedback names the student's file, never the grader's folders it was read from
    pages = [p.read_text() for p in out.glob("*/feedback.html")]
    gradescope = [p.read_text() for p in out.glob("*/results.json")]
    assert len(pages) == len(gradescope) == 5 and not any(str(tmp_path) in page for page in pages + gradescope)
    assert sum("copy.yaml: is a symbolic link" in page for page in gradescope) == 1
    assert sum("from <code>s1001.yaml</code>" in page for page in pages) == 1


def test_the_gradescope_recipe_refuses_a_linked_submission(tmp_path):
    """run_autograder: nhstudy grade knife_edge /autograder/submission/submission.yaml --format gradescope,html."""
    secret = _secret_file(tmp_path)
    for target in (secret, secret.parent):             # a link to a file, or to a folder of YAML files
        sub = tmp_path / "autograder" / "submission"
        sub.mkdir(parents=True, exist_ok=True)
        link = sub / "submission.yaml"
        if link.is_symlink():
            link.unlink()
        link.symlink_to(target)
        out = tmp_path / f"g-{target.name}"
        r = cli("grade", "knife_edge", link, "--out", out, "--format", "gradescope,html", "--quiet")
        assert r.exit_code == 0, r.output
        _assert_nothing_leaked(out)
        results = [json.loads(p.read_text()) for p in out.glob("*/results.json")]
        assert len(results) == 1 and results[0]["score"] == 0.0
        assert "is a symbolic link" in results[0]["output"]


def test_a_sparse_25gb_submission_is_refused_by_its_size_without_reading_it(tmp_path):
    from nhstudy.grading.submission import load_submission
    f = tmp_path / "big.yaml"
    with open(f, "wb") as fh:
        fh.truncate(2500 * 1024 ** 2)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    sub = load_submission(f)
    grown_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before
    assert grown_kb < 200_000, f"reading grew the process by {grown_kb} kB"
    assert [p.message for p in sub.problems] == [
        f"file of {2500 * 1024 ** 2} bytes is larger than the limit of 200000 for a submission"]
    assert sub.review == ("the file is too large",) and sub.doc is None


def test_a_submission_just_over_the_limit_is_refused_and_one_at_the_limit_is_read(tmp_path):
    from nhstudy.grading.submission import MAX_SUBMISSION_BYTES, load_submission
    head = "student: s1\nanswers: {}\n"
    at = tmp_path / "at.yaml"
    at.write_text(head + "#" * (MAX_SUBMISSION_BYTES - len(head) - 1) + "\n")
    assert at.stat().st_size == MAX_SUBMISSION_BYTES
    assert load_submission(at).student == "s1" and load_submission(at).problems == ()
    over = tmp_path / "over.yaml"
    over.write_text(head + "#" * (MAX_SUBMISSION_BYTES - len(head)) + "\n")
    assert "larger than the limit of 200000" in load_submission(over).problems[0].message


# -- 2. MathML -------------------------------------------------------------------------------------
PAYLOADS = (r"\text{</math><script>alert(1)</script>}", r"\href{javascript:alert(2)}{x}",
            r"\text{<script>alert(3)</script>}", r"\text{<b onclick='alert(4)'>b</b>}")


class _Markup(HTMLParser):
    """Every element and attribute as a browser's parser sees them, and which are inside <math>."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.elements, self.math_elements, self._math = [], [], 0

    def handle_starttag(self, tag, attrs):
        self.elements.append((tag, attrs))
        if tag == "math":
            self._math += 1
        if self._math:
            self.math_elements.append((tag, attrs))

    def handle_startendtag(self, tag, attrs):
        self.elements.append((tag, attrs))
        if self._math:
            self.math_elements.append((tag, attrs))

    def handle_endtag(self, tag):
        if tag == "math":
            self._math -= 1


def _assert_safe_html(text: str, where: str):
    from nhstudy.report.mathml import _ATTRIBUTES, _ELEMENTS
    assert "<script" not in text.lower(), where
    p = _Markup()
    p.feed(text)
    for tag, attrs in p.elements:
        assert tag != "script", where
        for name, value in attrs:
            assert not name.startswith("on"), f"{where}: <{tag} {name}=...>"
            assert "javascript:" not in (value or "").lower() or name == "alttext", f"{where}: <{tag} {name}>"
            if name == "href":          # the report's own links only: to a section or a file beside it
                assert tag == "a" and not re.match(r"^\s*[a-z][a-z0-9+.-]*:", value or "", re.I), (where, value)
    for tag, attrs in p.math_elements:
        assert tag in _ELEMENTS, f"{where}: <{tag}> inside <math>"
        assert all(name in _ATTRIBUTES or name in ("xmlns", "alttext") for name, _ in attrs), (where, tag, attrs)


def test_sanitize_mathml_keeps_mathml_drops_attributes_and_refuses_foreign_elements():
    from nhstudy.report.mathml import UnsafeMathML, sanitize_mathml
    ns = 'xmlns="http://www.w3.org/1998/Math/MathML"'
    good = f'<math {ns} display="inline"><mrow><msup><mi>x</mi><mn>2</mn></msup><mo>&lt;</mo><mspace width="0.1667em"/></mrow></math>'
    assert sanitize_mathml(good) == good
    dirty = (f'<math {ns} display="inline"><mrow href="javascript:a()" onclick="b()" style="x">'
             f'<mstyle mathcolor="url(javascript:c)"><mi>y</mi></mstyle></mrow></math>')
    assert sanitize_mathml(dirty) == f'<math {ns} display="inline"><mrow><mstyle><mi>y</mi></mstyle></mrow></math>'
    for bad in (f"<math {ns}><mtext></math><script>alert(1)</script></mtext></math>",       # not well-formed
                f"<math {ns}><mtext><script>alert(1)</script></mtext></math>",              # a foreign element
                f'<math {ns}><semantics><annotation-xml encoding="text/html"/></semantics></math>',
                f'<math {ns}><mi xmlns="http://www.w3.org/1999/xhtml">a</mi></math>',      # another namespace
                '<!DOCTYPE math [<!ENTITY a "b">]><math><mi>&a;</mi></math>',               # a declaration
                f"<mrow {ns}><mi>a</mi></mrow>"):                                         # not a <math>
        with pytest.raises(UnsafeMathML):
            sanitize_mathml(bad)


def test_latex_payloads_come_out_as_text_or_clean_mathml():
    from nhstudy.report.mathml import latex_to_mathml
    for latex in PAYLOADS:
        for display in (False, True):
            _assert_safe_html(str(latex_to_mathml(latex, display)), latex)
    assert "&lt;/math&gt;&lt;script&gt;alert(1)" in str(latex_to_mathml(PAYLOADS[0]))   # shown as its source
    assert "<mi>x</mi>" in str(latex_to_mathml(PAYLOADS[1]))                            # the link dropped, x kept


def _evil_assignment(tmp_path) -> Path:
    text = (ROOT / "assignments" / "knife_edge.yaml").read_text()
    old = 'prompt: "Write the mass matrix $M(q)$ in the coordinates $(x, y, \\\\phi)$."'
    assert old in text
    prompt = " and ".join(f"${p}$" for p in PAYLOADS).replace("'", "''")
    text = text.replace(old, f"prompt: '{prompt}'")
    text = text.replace("description: >-\n", f"description: >-\n  ${PAYLOADS[1]}$\n", 1)
    f = tmp_path / "knife_edge.yaml"          # the same name: the same seed, the same variants
    f.write_text(text)
    return f


def test_handout_and_key_of_an_assignment_with_payloads_are_safe(tmp_path):
    out = tmp_path / "h"
    r = cli("handout", _evil_assignment(tmp_path), "--key", "--format", "html", "--student", "s1001", "--out", out)
    assert r.exit_code == 0, r.output
    for name in ("handout.html", "key.html"):
        text = (out / name).read_text()
        _assert_safe_html(text, name)
        assert "&lt;/math&gt;&lt;script&gt;alert(1)&lt;/script&gt;" in text      # the prompt, as text


def test_feedback_of_an_assignment_with_payloads_is_safe(tmp_path):
    out = tmp_path / "g"
    r = cli("grade", _evil_assignment(tmp_path), CORRECT, "--out", out, "--format", "html,json,gradescope", "--quiet")
    assert r.exit_code == 0, r.output
    feedback = list(out.glob("*/feedback.html"))
    assert len(feedback) == 1
    _assert_safe_html(feedback[0].read_text(), "feedback.html")
    assert json.loads(next(out.glob("*/grade.json")).read_text())["score"] == 15.0


TINY_STUDY = """\
title: tiny
system: tiny.yaml
formulations: [lagrange_dalembert]
simulations:
  - {name: s, initial: {x: 1, y: 0, dot(x): 0, dot(y): 1}, t_end: 1, samples: 20}
report: {formats: [json]}
"""


def test_report_from_a_results_json_with_a_forged_latex_field_is_safe(tmp_path):
    (tmp_path / "tiny.yaml").write_text((ROOT / "tests" / "fuzz_corpus" / "systems" / "tiny.yaml").read_text())
    (tmp_path / "study.yaml").write_text(TINY_STUDY)
    out = tmp_path / "out"
    r = cli("run", tmp_path / "study.yaml", "--out", out, "--format", "json", "--quiet")
    assert r.exit_code == 0, r.output
    results = json.loads((out / "results.json").read_text())
    entries = results["equations"]["lagrange_dalembert"]
    first = next(e for e in entries if isinstance(e, dict) and "latex" in e)
    entries[:] = [{**first, "latex": p} for p in PAYLOADS]          # every payload, one equation each
    (out / "results.json").write_text(json.dumps(results))
    r = cli("report", out, "--format", "html")
    assert r.exit_code == 0, r.output
    text = (out / "report.html").read_text()
    _assert_safe_html(text, "report.html")
    assert "&lt;/math&gt;&lt;script&gt;alert(1)&lt;/script&gt;" in text


# -- 3. assignments that ended in exit 3 -------------------------------------------------------------
def _assignment(tmp_path, old, new) -> Path:
    text = (ROOT / "assignments" / "knife_edge.yaml").read_text()
    assert old in text
    f = tmp_path / "a.yaml"
    f.write_text(text.replace(old, new, 1))
    return f


@pytest.mark.parametrize("old, new, says", [
    ("system: knife_edge", "system: null",
     "a.yaml:2: system: found null (the key is empty); expected a bundled system's name"),
    ("alpha: {from: 0.1, to: 0.5, step: 0.1}", "alpha: {from: 0, to: 1.0e+308, step: 1.0e-300}",
     "variants.parameters.alpha: from 0, to 1e+308, step 1e-300 gives more than 1.0e+308 values; expected at "
     "most 1000"),
    ("alpha: {from: 0.1, to: 0.5, step: 0.1}", "alpha: {from: 0, to: 1, step: 1.0e-6}",
     "variants.parameters.alpha: from 0, to 1, step 1e-06 gives 1e+06 values; expected at most 1000"),
])
def test_assignments_that_were_internal_errors_are_exit_2(tmp_path, old, new, says):
    f = _assignment(tmp_path, old, new)
    for args in (("validate", f), ("grade", f, CORRECT, "--out", tmp_path / "g", "--quiet")):
        r = cli(*args)
        assert r.exit_code == 2, r.output
        assert says in r.output and "internal error" not in r.output
    assert not (tmp_path / "g").exists()


def test_equilibria_that_are_not_a_list_with_a_stability_question_is_exit_2(tmp_path):
    text = (ROOT / "assignments" / "rolling_coin.yaml").read_text()
    start = text.index("\nequilibria:")
    end = text.index("\nquestions:")
    f = tmp_path / "a.yaml"
    f.write_text(text[:start] + "\nequilibria: 1" + text[end:])
    r = cli("validate", f)
    assert r.exit_code == 2 and "internal error" not in r.output, r.output
    assert "equilibria" in r.output
