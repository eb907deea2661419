"""A claim about a family names its branch by a sign condition and gets a verdict per branch.

The family is known in closed form. A particle on a spring of natural length r0 to the origin
(V = k/2 (r - r0)^2) moves on circles r = x (pinned at y = 0) with y' = omega x; m omega^2 r =
k (r - r0) gives y'^2 = k x (x - r0)/m, for x >= r0 only. The family in x folds at x = r0, where
omega = 0 (the particle at rest at r0), and comes back as its mirror, y' < 0. So y' =
+sqrt(k x (x - r0)/m) holds on the branch y' > 0 and fails on the other, and y'^2 = k x (x - r0)/m on
both."""
from __future__ import annotations

import math

import pytest

from nhstudy.core.errors import InputError
from nhstudy.study.load import load_study

SYSTEM = """name: spring_orbit
parameters: {m: 1.5, k: 2, r0: 1}
coordinates: [x, y]
kinetic: m/2*(dot(x)**2 + dot(y)**2)
potential: k/2*(sqrt(x**2 + y**2) - r0)**2
symmetries:
  - name: rotation
    generator: {x: -y, y: x}
"""

STUDY = """title: circular orbits on a spring
system: system.yaml
equilibria:
  - name: orbit
    symmetries: [rotation]
    pin: {y: 0}
    family: {name: radius, expr: x, values: {from: 0.55, to: 2.05, num: 16}, start: 1.55}
    guess: {x: 1.5, dot(y): 1}
    omega: {rotation: 0.7}
claims:
"""

CLAIMS = """  - {name: speed on the forward branch, value: dot(y), at: orbit, equals: sqrt(k*x*(x - r0)/m), tol: 1.0e-8,
     branch: "dot(y) > 0"}
  - {name: speed on the mirror, value: dot(y), at: orbit, equals: -sqrt(k*x*(x - r0)/m), tol: 1.0e-8,
     branch: {dot(y): negative}}
  - {name: speed squared, value: dot(y)**2, at: orbit, equals: k*x*(x - r0)/m, tol: 1.0e-8}
  - {name: speed, value: dot(y), at: orbit, equals: sqrt(k*x*(x - r0)/m), tol: 1.0e-8}
  - {name: moving, value: dot(y)**2, at: orbit, at_least: 0, branch: ["dot(y) > 0", "x < 1.8"]}
  - {name: stable forward, stability: orbit, equals: stable, branch: "dot(y) > 0"}
"""


@pytest.fixture(scope="module")
def claims(tmp_path_factory):
    from nhstudy.pipeline.run import run_study
    import json
    d = tmp_path_factory.mktemp("orbit")
    (d / "system.yaml").write_text(SYSTEM)
    (d / "study.yaml").write_text(STUDY + CLAIMS)
    run_study(str(d / "study.yaml"), out_dir=d / "out", formats=["json"], quiet=True)
    data = json.loads((d / "out" / "results.json").read_text())
    return {c["name"]: c for c in data["claims"]}, data["equilibria"]["orbit"]


def test_the_family_has_both_branches_and_folds_at_the_rest_length(claims):
    _, rec = claims
    fold = [e for e in rec["ends"] if e["kind"] == "fold"]
    assert len(fold) == 1 and fold[0]["at"] == pytest.approx(1.0, abs=1e-7)
    for p in rec["points"]:
        if p["status"] == "ok":
            x, v = p["state"]["x"], p["state"]["dot(y)"]
            assert v ** 2 == pytest.approx(2 * x * (x - 1) / 1.5, abs=1e-10)
            assert (v > 0) == (p["branch"] == 0)


def test_a_branch_qualified_claim_gets_a_verdict_per_branch(claims):
    c, _ = claims
    fwd = c["speed on the forward branch"]
    assert fwd["verdict"] == "confirmed"
    assert [(b["branch"], b["verdict"]) for b in fwd["branches"]] == [("dot(y) > 0", "confirmed"),
                                                                      ("dot(y) <= 0", "refuted")]
    assert "per branch: dot(y) > 0: confirmed; dot(y) <= 0: refuted" in fwd["detail"]
    mirror = c["speed on the mirror"]
    assert mirror["verdict"] == "confirmed"
    assert [(b["branch"], b["verdict"]) for b in mirror["branches"]] == [("dot(y) < 0", "confirmed"),
                                                                         ("dot(y) >= 0", "refuted")]
    # its range: -sqrt(k x (x - r0)/m) over the grid values 1.05 .. 2.05 of the mirror branch
    lo, hi = mirror["value_range"]
    assert lo == pytest.approx(-math.sqrt(2 * 2.05 * 1.05 / 1.5), rel=1e-9)
    assert hi == pytest.approx(-math.sqrt(2 * 1.05 * 0.05 / 1.5), rel=1e-9)


def test_without_a_branch_the_whole_family_decides_and_each_continuation_branch_is_reported(claims):
    c, _ = claims
    assert c["speed squared"]["verdict"] == "confirmed"
    assert [b["verdict"] for b in c["speed squared"]["branches"]] == ["confirmed", "confirmed"]
    speed = c["speed"]
    assert speed["verdict"] == "refuted"                 # the mirror branch has y' < 0
    labels = [b["branch"] for b in speed["branches"]]
    assert labels[0].startswith("continuation branch 0 (from the start value")
    assert labels[1].startswith("continuation branch 1 (past the fold at 1") and "dot(y) < 0" in labels[1]
    assert [b["verdict"] for b in speed["branches"]] == ["confirmed", "refuted"]


def test_several_conditions_and_stability_on_a_branch(claims):
    c, _ = claims
    moving = c["moving"]
    assert moving["verdict"] == "confirmed" and moving["samples"] == 8        # x = 1.05 .. 1.75 on y' > 0
    assert moving["branches"][0]["branch"] == "dot(y) > 0 and x < 1.8"
    assert c["stable forward"]["verdict"] == "confirmed"


@pytest.mark.parametrize("branch, path, words", [
    ('"dot(y) = 0"', "claims[0].branch", "expected one comparison of two expressions"),
    ('"dot(z) > 0"', "claims[0].branch", "undeclared name(s) dot(z)"),
    ("{dot(y): upward}", "claims[0].branch.dot(y)", "expected one of positive, negative"),
    ("[]", "claims[0].branch", "expected a sign condition"),
])
def test_a_bad_branch_is_refused_with_its_place(tmp_path, branch, path, words):
    (tmp_path / "system.yaml").write_text(SYSTEM)
    claim = f"  - {{name: c, value: dot(y), at: orbit, equals: 0, branch: {branch}}}\n"
    (tmp_path / "study.yaml").write_text(STUDY + claim)
    with pytest.raises(InputError) as err:
        load_study(tmp_path / "study.yaml")
    found = [q for q in err.value.problems if q.path == path]
    assert found and words in found[0].message and found[0].line == 11, [str(q) for q in err.value.problems]
