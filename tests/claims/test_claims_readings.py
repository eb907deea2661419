"""Verdicts fair to the paper: a typo is refuted as printed and confirmed with the study's small
repair (counted apart from errors); a repair larger than one sign, factor, number, index or symbol
is refused at validation; a garbled print is undetermined next to its reading's verdict.

The reference values are derived by hand in each test (the knife edge on a plane inclined at
alpha: the speed along the blade v = x' cos(phi) + y' sin(phi) has v' = g sin(alpha) cos(phi), the
component of gravity along the blade, the constraint force being normal to it)."""
from __future__ import annotations

import pytest

from nhstudy.claims import check_model
from nhstudy.claims.edits import describe, one_edit
from nhstudy.core.errors import InputError
from nhstudy.input.expr import parse
from nhstudy.input.model import load_system, resolve_system
from nhstudy.study.load import load_study
from nhstudy.report.summary import summary_lines
from nhstudy.report.verdicts import claim_counts

SPEED = "dot(x)*cos(phi) + dot(y)*sin(phi)"


@pytest.fixture(scope="module")
def knife():
    return load_system(resolve_system("knife_edge")).with_parameters({"alpha": 0.3, "g": 9.81})


def _one(model, claim):
    return check_model(model, [claim])[0]


def test_a_sign_typo_is_refuted_as_printed_and_confirmed_with_its_repair(knife):
    rec = _one(knife, {"name": "speed rate", "rate": SPEED, "equals": "-g*sin(alpha)*cos(phi)",
                       "reading": [{"repair": "the sign of the gravity term", "equals": "g*sin(alpha)*cos(phi)"}]})
    assert rec["verdict"] == "refuted" and rec["typo"] is True
    assert rec["reading"]["verdict"] == "confirmed" and rec["reading"]["edit"].startswith("one sign")
    assert rec["verdict_text"] == "refuted as printed; confirmed with the repair 'the sign of the gravity term'"
    assert rec["difference"] is not None                       # the printed claim's own difference is kept
    assert claim_counts([rec]) == {"confirmed": 0, "refuted": 0, "typo": 1, "undetermined": 0, "unreadable": 0}
    lines = summary_lines({"claims": [rec]}, ".", [], 0)
    assert any("1 typo (refuted as printed, confirmed with a small repair)" in ln for ln in lines)
    assert any(ln.split()[:2] == ["typo", "speed"] for ln in lines)


def test_a_small_repair_that_does_not_hold_leaves_an_error(knife):
    # twice the true rate; halving is one factor, but the repair offered flips the sign instead
    rec = _one(knife, {"name": "speed rate", "rate": SPEED, "equals": "2*g*sin(alpha)*cos(phi)",
                       "reading": [{"repair": "the sign", "equals": "-2*g*sin(alpha)*cos(phi)"}]})
    assert rec["verdict"] == "refuted" and rec["typo"] is False
    assert [r["verdict"] for r in rec["readings"]] == ["refuted"]
    assert "do not rescue it" in rec["detail"]
    assert claim_counts([rec])["refuted"] == 1


def test_a_claim_confirmed_as_printed_does_not_use_its_reading(knife):
    rec = _one(knife, {"name": "speed rate", "rate": SPEED, "equals": "g*sin(alpha)*cos(phi)",
                       "reading": [{"repair": "the sign", "equals": "-g*sin(alpha)*cos(phi)"}]})
    assert rec["verdict"] == "confirmed" and rec["typo"] is False and "readings" not in rec


def test_a_garbled_print_is_undetermined_next_to_its_reading(knife):
    rec = _one(knife, {"name": "speed rate", "rate": SPEED, "equals": "g*sin(alpha)*cos(phi)*dot(x)**2 - 3",
                       "unreadable": "the extraction lost the fraction bar",
                       "reading": [{"repair": "the fraction bar restored", "equals": "g*sin(alpha)*cos(phi)"}]})
    assert rec["verdict"] == "undetermined" and rec["unreadable"] == "the extraction lost the fraction bar"
    assert rec["reading"]["verdict"] == "confirmed" and rec["typo"] is False
    assert rec["detail"].startswith("the printed form is unreadable: the extraction lost the fraction bar")
    assert claim_counts([rec]) == {"confirmed": 0, "refuted": 0, "typo": 0, "undetermined": 1, "unreadable": 1}


def test_the_tool_says_whether_it_sees_the_garbling_itself(knife):
    # the knife edge is reversible (no force depends on the velocities): v is odd in them, so v' is
    # even; a print with an odd part (a stray dot) is garbled in a way the tool can see
    seen = _one(knife, {"name": "v'", "rate": SPEED, "equals": "g*sin(alpha)*cos(phi) + dot(phi)",
                        "unreadable": "a stray dot", "reading": [{"repair": "dot removed",
                                                                  "equals": "g*sin(alpha)*cos(phi)"}]})
    assert seen["printed_evidence"].startswith("nhstudy's own check agrees that the print is garbled")
    assert "mixes even and odd parts" in seen["detail"]
    unseen = _one(knife, {"name": "v'", "rate": SPEED, "equals": "g*sin(alpha)*cos(phi)*dot(x)**2 - 3",
                          "unreadable": "the fraction bar", "reading": [{"repair": "bar restored",
                                                                         "equals": "g*sin(alpha)*cos(phi)"}]})
    assert unseen["printed_evidence"].startswith("nhstudy sees no parity defect")


def test_a_trace_through_a_typo_counts_it_by_its_repair(knife):
    recs = check_model(knife, [
        {"name": "step", "rate": SPEED, "equals": "-g*sin(alpha)*cos(phi)",
         "reading": [{"repair": "the sign", "equals": "g*sin(alpha)*cos(phi)"}]},
        {"name": "next", "rate": "dot(phi)", "equals": "1", "trace": ["step"]}])
    assert "step: refuted as printed, confirmed with the repair 'the sign'" in recs[1]["detail"]
    assert "every traced step is confirmed" in recs[1]["detail"]
    assert recs[1]["trace"] == [{"name": "step", "verdict": "refuted", "typo": True}]


STUDY = """title: readings
system: knife_edge
parameters: {{alpha: 0.3}}
claims:
  - name: speed rate
    rate: dot(x)*cos(phi) + dot(y)*sin(phi)
    equals: -g*sin(alpha)*cos(phi)
    reading:
      - repair: {repair}
        equals: {equals}
"""


def test_a_repair_too_large_is_refused_at_validation_with_its_line(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(STUDY.format(repair="'sign and a factor'", equals="2*g*sin(alpha)*cos(phi)*dot(phi)"))
    with pytest.raises(InputError) as err:
        load_study(p)
    (problem,) = err.value.problems
    assert problem.file == str(p) and problem.path == "claims[0].reading[0]" and problem.line == 9
    assert "not a small repair" in problem.message and "more than one sign, factor, number or symbol" in problem.message
    assert "-g*sin(alpha)*cos(phi)" in problem.message and "unreadable" in problem.message


def test_its_small_twin_validates(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(STUDY.format(repair="'the sign'", equals="g*sin(alpha)*cos(phi)"))
    assert load_study(p).claims[0]["reading"][0]["repair"] == "the sign"


def test_a_reading_changes_expressions_only_and_needs_its_words(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(STUDY.format(repair="''", equals="g*sin(alpha)*cos(phi)")
                 + "  - {name: other, rate: dot(phi), equals: 1, reading: [{repair: 'looser', tol: 1.0}]}\n"
                 + "  - {name: third, rate: dot(phi), equals: 1, unreadable: garbled}\n")
    with pytest.raises(InputError) as err:
        load_study(p)
    msgs = {q.path: q.message for q in err.value.problems}
    assert "required key 'repair' is missing or empty" in msgs["claims[0].reading[0]"]
    assert "unknown key 'tol'" in msgs["claims[1].reading[0].tol"]
    assert "needs a `reading:`" in msgs["claims[2].unreadable"]


@pytest.mark.parametrize("printed, repaired, kind", [
    ("-1/(M*R**2)", "-4/(M*R**2)", "number"),
    ("a*x + b*y", "a*x - b*y", "sign"),
    ("m*g*x", "m*g*x/2", "factor"),
    ("R*(g*dot(e) + h*f)", "R*(g*dot(e) + h*dot(f))", "symbol"),
    ("lambda_1*cos(q) + F", "lambda_3*cos(q) + F", "symbol"),
    ("x**2 + y", "x**3 + y", "number"),
])
def test_one_edit_is_measured_on_the_parsed_expressions(printed, repaired, kind):
    e = one_edit(parse(printed), parse(repaired))
    assert e is not None and e.kind == kind


@pytest.mark.parametrize("printed, repaired", [
    ("a*x + b*y", "a*x - b*y + c"),         # a sign and a term
    ("a - b + c", "a + b - c"),             # two signs
    ("sin(x)", "cos(x)"),                   # another function
    ("m*g*x", "2*m*g*y"),                   # a factor and a symbol
    ("x", "x"),                             # nothing
    ("0.3142", "0.7549"),                   # another measured value, not a misprinted factor
])
def test_more_than_one_edit_is_not_small(printed, repaired):
    assert one_edit(parse(printed), parse(repaired)) is None


def test_several_entries_may_share_one_edit_but_not_make_different_ones():
    # (33) of seed 000: m_k x_k'' = (-1)^k lambda_k + (2-k) F, with lambda_k for lambda_3 (k = 1, 2)
    l1, l2, l3, F = (parse(s) for s in ("lambda_1", "lambda_2", "lambda_3", "F"))
    printed = {"value": {"x1": -l1 + F, "x2": l2}}
    edit, why = describe(printed, {"value": {"x1": -l3 + F, "x2": l3}}, "matrix")
    assert edit is not None and edit.kind == "symbol" and edit.new == "lambda_3" and "x1" in edit.where
    edit, why = describe(printed, {"value": {"x1": -l3 + F, "x2": -l2}}, "matrix")
    assert edit is None and "different edits" in why
