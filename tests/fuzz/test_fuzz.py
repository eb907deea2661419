"""Fuzzing: mutated bundled systems, studies, assignments and test submissions, byte-level edits,
generated expressions, small runs, grading and handouts. The property (tests/fuzz_support.py): every command ends within its --time-limit with exit
0, 1 or 2 and no traceback; exit 3 (an internal error) fails the test and keeps the input.

The default run tries a few hundred inputs (derandomized, so the same ones every time); ``-m slow``
tries thousands, with fresh random inputs each time.
"""
from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzz_support import (ASSIGNMENTS, ROOT, STUDIES, SUBMISSIONS, SYSTEMS, TIME_LIMIT, bundled, byte_mutated, dump,
                          expressions, mutated, run_and_check)

_COMMON = dict(deadline=None, database=None, print_blob=True,
               suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                      HealthCheck.filter_too_much])


def fast(n):
    return settings(max_examples=n, derandomize=True, **_COMMON)


def slow(n):
    return settings(max_examples=n, **_COMMON)


pytestmark = pytest.mark.filterwarnings("ignore::hypothesis.errors.HypothesisWarning")   # large reprs of examples

SYSTEM_DATA = {name: bundled("systems", name) for name in SYSTEMS}
STUDY_DATA = {name: bundled("studies", name) for name in STUDIES}
TEXTS = [(ROOT / "systems" / f"{n}.yaml").read_text() for n in SYSTEMS] + \
        [dump(STUDY_DATA[n]) for n in STUDIES]

systems = st.sampled_from(SYSTEMS).flatmap(lambda n: mutated(SYSTEM_DATA[n]))
studies = st.sampled_from(STUDIES).flatmap(lambda n: mutated(STUDY_DATA[n]))
edited_bytes = st.sampled_from(TEXTS).flatmap(byte_mutated)


def _validate(text_or_bytes, label):
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "input.yaml"
        f.write_bytes(text_or_bytes if isinstance(text_or_bytes, bytes) else text_or_bytes.encode("utf-8"))
        run_and_check(["validate", "--time-limit", TIME_LIMIT, f], [f], label)


def _derive(text, label):
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "system.yaml"
        f.write_text(text, encoding="utf-8")
        run_and_check(["derive", "--time-limit", TIME_LIMIT, f], [f], label)


# -- validate ----------------------------------------------------------------------------------------
@fast(100)
@given(systems)
def test_validate_mutated_systems(data):
    _validate(dump(data), "system")


@fast(60)
@given(studies)
def test_validate_mutated_studies(data):
    _validate(dump(data), "study")


@fast(100)
@given(edited_bytes)
def test_validate_byte_edited_files(raw):
    _validate(raw, "bytes")


# -- derive ------------------------------------------------------------------------------------------
SMALL = """\
name: fuzzed
parameters: {{m: 1, g: 9.81}}
coordinates: [x, y]
kinetic: {kinetic}
potential: {potential}
constraints:
  nonholonomic:
    - {{name: roll, expr: {constraint}}}
forces: {{x: {force}}}
"""


@st.composite
def small_systems(draw):
    e = expressions(("x", "y", "m", "g"))
    kinetic = draw(st.one_of(st.just("m/2*(dot(x)**2 + dot(y)**2)"),
                             e.map(lambda s: f"m/2*(dot(x)**2 + dot(y)**2)*(2 + sin({s}))"), e))
    potential = draw(st.one_of(st.just("m*g*y"), e))
    constraint = draw(st.one_of(st.just("dot(x) - y*dot(y)"), e.map(lambda s: f"dot(x) - ({s})*dot(y)"), e))
    force = draw(st.one_of(st.just("0"), e))
    quote = lambda s: "'" + s.replace("'", "''") + "'"   # noqa: E731
    return SMALL.format(kinetic=quote(kinetic), potential=quote(potential), constraint=quote(constraint),
                        force=quote(force))


@fast(40)
@given(small_systems())
def test_derive_generated_expressions(text):
    _derive(text, "derive")


# -- small runs --------------------------------------------------------------------------------------
TINY = {"title": "tiny", "system": "knife_edge", "formulations": ["lagrange_dalembert"],
        "simulations": [{"name": "s", "initial": {"x": 0, "y": 0, "phi": 0, "dot(x)": 1, "dot(phi)": 1},
                         "t_end": 1, "samples": 20}],
        "checks": {"energy_drift": 1.0e-6, "constraint_drift": 1.0e-6}, "report": {"formats": ["json"]}}


def _run(data, label):
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "study.yaml"
        f.write_text(dump(data), encoding="utf-8")
        run_and_check(["run", "--time-limit", TIME_LIMIT, "--format", "json", "--quiet", "--out", Path(d) / "out", f],
                      [f], label)


@fast(8)
@given(mutated(TINY, max_mutations=2))
def test_small_runs_of_mutated_studies(data):
    _run(data, "run")


# -- assignments and submissions: validate, grade, handout ----------------------------------------
import yaml  # noqa: E402


def _submission_files():
    return sorted(SUBMISSIONS.glob("*/*.yaml"))


def _submission_data():
    out = []
    for f in _submission_files():
        try:
            out.append((f.parent.name, yaml.safe_load(f.read_text(encoding="utf-8"))))
        except yaml.YAMLError:          # the one with a python tag: only byte-edited
            continue
    return out


ASSIGNMENT_DATA = {name: bundled("assignments", name) for name in ASSIGNMENTS}
SUBMISSION_DATA = _submission_data()
GRADING_TEXTS = [(ROOT / "assignments" / f"{n}.yaml").read_text() for n in ASSIGNMENTS] + \
                [f.read_text(encoding="utf-8") for f in _submission_files()]

assignments = st.sampled_from(ASSIGNMENTS).flatmap(lambda n: mutated(ASSIGNMENT_DATA[n]))
submissions = st.sampled_from(range(len(SUBMISSION_DATA))).flatmap(
    lambda i: st.tuples(st.just(SUBMISSION_DATA[i][0]), mutated(SUBMISSION_DATA[i][1])))
edited_submissions = st.sampled_from(_submission_files()).flatmap(
    lambda f: st.tuples(st.just(f.parent.name), byte_mutated(f.read_text(encoding="utf-8"))))
edited_grading_bytes = st.sampled_from(GRADING_TEXTS).flatmap(byte_mutated)
GRADE_FORMATS = "html,json,gradescope"


def _grade(assignment, raw, label):
    """``nhstudy grade ASSIGNMENT submission.yaml``; ``assignment`` a bundled name or YAML data."""
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "submission.yaml"
        f.write_bytes(raw if isinstance(raw, bytes) else raw.encode("utf-8"))
        files = [f]
        if not isinstance(assignment, str):
            a = Path(d) / "assignment.yaml"
            a.write_text(dump(assignment), encoding="utf-8")
            assignment, files = a, [a, f]
        run_and_check(["grade", assignment, f, "--out", Path(d) / "out", "--format", GRADE_FORMATS, "--quiet",
                       "--workers", "1"], files, label)


def _handout(data, key, label):
    with tempfile.TemporaryDirectory() as d:
        a = Path(d) / "assignment.yaml"
        a.write_text(dump(data), encoding="utf-8")
        run_and_check(["handout", a, "--format", "html", "--student", "s1", "--out", Path(d) / "out"]
                      + (["--key"] if key else []), [a], label)


@fast(25)
@given(assignments)
def test_validate_mutated_assignments(data):
    _validate(dump(data), "assignment")


@fast(25)
@given(submissions)
def test_validate_mutated_submissions(pair):
    _validate(dump(pair[1]), "submission")


@fast(15)
@given(edited_grading_bytes)
def test_validate_byte_edited_assignments_and_submissions(raw):
    _validate(raw, "grading-bytes")


@fast(6)
@given(submissions)
def test_grade_mutated_submissions(pair):
    _grade(pair[0], dump(pair[1]), "grade-submission")


@fast(4)
@given(edited_submissions)
def test_grade_byte_edited_submissions(pair):
    _grade(pair[0], pair[1], "grade-bytes")


@fast(4)
@given(st.sampled_from(["knife_edge"]).flatmap(lambda n: mutated(ASSIGNMENT_DATA[n], max_mutations=2)))
def test_grade_against_mutated_assignments(data):
    _grade(data, (SUBMISSIONS / "knife_edge" / "correct.yaml").read_text(encoding="utf-8"), "grade-assignment")


@fast(5)
@given(assignments, st.booleans())
def test_handout_of_mutated_assignments(data, key):
    _handout(data, key, "handout")


# -- the long versions (-m slow) ---------------------------------------------------------------------
@pytest.mark.slow
@slow(2000)
@given(systems)
def test_validate_mutated_systems_long(data):
    _validate(dump(data), "system")


@pytest.mark.slow
@slow(1000)
@given(studies)
def test_validate_mutated_studies_long(data):
    _validate(dump(data), "study")


@pytest.mark.slow
@slow(2000)
@given(edited_bytes)
def test_validate_byte_edited_files_long(raw):
    _validate(raw, "bytes")


@pytest.mark.slow
@slow(600)
@given(small_systems())
def test_derive_generated_expressions_long(text):
    _derive(text, "derive")


@pytest.mark.slow
@slow(150)
@given(mutated(TINY, max_mutations=3))
def test_small_runs_of_mutated_studies_long(data):
    _run(data, "run")


@pytest.mark.slow
@slow(1000)
@given(assignments)
def test_validate_mutated_assignments_long(data):
    _validate(dump(data), "assignment")


@pytest.mark.slow
@slow(1000)
@given(submissions)
def test_validate_mutated_submissions_long(pair):
    _validate(dump(pair[1]), "submission")


@pytest.mark.slow
@slow(1000)
@given(edited_grading_bytes)
def test_validate_byte_edited_assignments_and_submissions_long(raw):
    _validate(raw, "grading-bytes")


@pytest.mark.slow
@slow(200)
@given(submissions)
def test_grade_mutated_submissions_long(pair):
    _grade(pair[0], dump(pair[1]), "grade-submission")


@pytest.mark.slow
@slow(200)
@given(edited_submissions)
def test_grade_byte_edited_submissions_long(pair):
    _grade(pair[0], pair[1], "grade-bytes")


@pytest.mark.slow
@slow(100)
@given(assignments)
def test_grade_against_mutated_assignments_long(data):
    name = next((n for n in ASSIGNMENTS if ASSIGNMENT_DATA[n].get("title") == data.get("title")), "knife_edge")
    _grade(data, (SUBMISSIONS / name / "correct.yaml").read_text(encoding="utf-8"), "grade-assignment")


@pytest.mark.slow
@slow(150)
@given(assignments, st.booleans())
def test_handout_of_mutated_assignments_long(data, key):
    _handout(data, key, "handout")
