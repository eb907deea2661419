"""Teaching assignments: an assignment file sets questions on a system; nhstudy derives the answer
key itself, grades each student's submission against it at that student's own parameter values,
accepts every equivalent form, names the mistake, and never shows the derived answer unless the
assignment says ``reveal: true``.

    load_assignment(ref) -> Assignment          assignment.py (validation, located problems)
    load_submission(path, question_ids) -> Submission    submission.py (untrusted: never raises)
    grade_submission(assignment, path) -> record          question.py (one student)

Questions are graded by the claims engine (nhstudy.claims): a question's ``check`` is a claim
whose answer slot the student's answer fills; judging.py adds the equivalences, per-entry credit
and the named slips (diagnose.py, which also decides what may be shown). The derived side is
prepared once per variant (reference.py) and cached.
"""
from importlib import import_module

__all__ = ["Assignment", "Question", "load_assignment", "resolve_assignment", "Submission", "load_submission",
           "grade_submission", "grade"]

# imported on first use (PEP 562), so that `import nhstudy` and the command line stay quick
_WHERE = {"Assignment": "assignment", "Question": "assignment", "resolve_assignment": "assignment", "Submission": "submission", "load_submission": "submission",
          "grade_submission": "question"}


def __getattr__(name):
    if name in _WHERE:
        return getattr(import_module(f".{_WHERE[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def load_assignment(ref):
    """Read and validate an assignment (a path or a bundled name); see nhstudy.grading.assignment."""
    from .assignment import load_assignment as load
    return load(ref)


def grade(assignment, submission) -> dict:
    """Grade one submission (a path) against an assignment (an Assignment, a path or a bundled name);
    the student's record (see nhstudy.grading.question)."""
    from .assignment import Assignment
    from .question import grade_submission
    a = assignment if isinstance(assignment, Assignment) else load_assignment(assignment)
    return grade_submission(a, submission)
