"""The bracket of seed 002 evaluated numerically at states (nhstudy.numeric.bracket).

Checked against two things computed another way: the symbolic structure (nhstudy.derive.bracket,
the symbolic inverses of the metric and of A K^-1 A^T) where it can be formed, and the
Lagrange-d'Alembert equations with multipliers, whose accelerations the bracket's flow must
reproduce on the constraint distribution. On the ten-coordinate tractor with seven trailers, the
canonical relations of the Legendre transform ([q^i, p_j] = -delta_ij, [p_i, p_j] = 0), written
out by hand in studies/n_trailer.yaml, must hold.
"""
import json
import pathlib

import numpy as np
import pytest
import sympy as sp
import yaml

from nhstudy import derive, load_system
from nhstudy.claims import check_model
from nhstudy.derive.bracket import bracket_structure, random_admissible_states
from nhstudy.derive.common import parameter_subs
from nhstudy.input.expr import TIME
from nhstudy.numeric import compile as compile_problem
from nhstudy.numeric.bracket import NumericBracket, numeric_bracket

ROOT = pathlib.Path(__file__).resolve().parents[2]
SYSTEMS, STUDIES = ROOT / "systems", ROOT / "studies"


def states_of(model, nb, count=6, seed=3):
    return [np.array([p[s] for s in nb.state_names]) for p in random_admissible_states(model, count, seed=seed)]


@pytest.mark.parametrize("name", ["rolling_coin", "knife_edge", "pseudo_rigid_disc"])
def test_numeric_brackets_equal_the_symbolic_ones(name):
    model = load_system(SYSTEMS / f"{name}.yaml")
    nb, bs = NumericBracket(model), bracket_structure(model)
    subs = parameter_subs(model)
    z = nb.q + nb.u
    pairs = [(z[0], z[-1]), (z[1], z[-2]), (z[-1], z[-2]), (z[0] * z[-1], sp.sin(z[1]) * z[-1] ** 2)]
    xs = states_of(model, nb)
    worst = 0.0
    for f1, f2 in pairs:
        for kind in ("nonholonomic", "poisson"):
            exact = sp.lambdify((TIME,) + z, getattr(bs, kind)(f1, f2).xreplace(subs))
            for x in xs:
                a, b = float(exact(0.0, *x)), getattr(nb, kind)(f1, f2, 0.0, x)
                worst = max(worst, abs(a - b) / max(1.0, abs(a)))
    assert worst < 1e-12
    # the vector field: the symbolic bracket formulation's (q', u') at the same states
    field = bs.vector_field(forces=True).xreplace(subs)
    f = sp.lambdify((TIME,) + z, list(field))
    for x in xs:
        np.testing.assert_allclose(nb.rhs(0.0, x), np.array(f(0.0, *x), dtype=float), rtol=1e-12, atol=1e-12)


def field_matches_lagrange_dalembert(name, count=6):
    model = load_system(SYSTEMS / f"{name}.yaml")
    nb = NumericBracket(model)
    problem = compile_problem(derive(model, ["lagrange_dalembert"]).primary, model.parameter_values)
    for x in states_of(model, nb, count):
        a = problem.rhs(0.0, x)
        assert np.max(np.abs(nb.rhs(0.0, x) - a)) <= 1e-12 * max(1.0, np.max(np.abs(a)))


@pytest.mark.parametrize("name", ["rolling_coin", "knife_edge", "pseudo_rigid_disc", "rolling_disk",
                                  "chaplygin_ball", "rattleback", "cart_pendulum", "flexible_joint"])
def test_numeric_bracket_field_is_lagrange_dalembert(name):
    field_matches_lagrange_dalembert(name)


@pytest.mark.slow
def test_numeric_bracket_field_is_lagrange_dalembert_on_the_bicycle():
    field_matches_lagrange_dalembert("whipple_bicycle", count=4)


def test_the_bracket_past_its_symbolic_size_is_numeric_named_or_not():
    model = load_system(SYSTEMS / "n_trailer.yaml")
    for formulations in (None, ["lagrange_dalembert", "bracket"]):
        d = derive(model, formulations)
        assert d.status["bracket"].startswith("numeric: ") and "10 coordinates" in d.status["bracket"]
        assert "bracket" not in d.equations


def test_the_default_bracket_is_numeric_and_a_named_one_symbolic():
    model = load_system(SYSTEMS / "knife_edge.yaml")
    default = derive(model)
    assert default.status["bracket"].startswith("numeric: ")
    assert "the default set evaluates it at states" in default.status["bracket"]
    assert "bracket" not in default.equations
    named = derive(model, ["lagrange_dalembert", "bracket"])
    assert named.status["bracket"] == "ok" and "bracket" in named.equations


def test_numeric_status_of_an_affine_constraint_is_not_applicable(tmp_path):
    from nhstudy.derive import _numeric_bracket_status
    p = tmp_path / "belt.yaml"
    p.write_text("name: belt\nparameters: {m: 1, v: 2}\ncoordinates: [x, y, phi]\n"
                 "kinetic: m/2*(dot(x)**2 + dot(y)**2 + dot(phi)**2)\n"
                 "constraints:\n  nonholonomic:\n    - {name: pushed, expr: dot(x)*sin(phi) - dot(y)*cos(phi) - v}\n")
    status = _numeric_bracket_status(load_system(p), "for the test")
    assert status.startswith("not_applicable: affine") and "pushed" in status


def test_the_disc_bracket_claims_get_the_same_verdicts_numerically(monkeypatch):
    """The thesis's 28 bracket claims, once with the symbolic bracket and once evaluated at states."""
    study = yaml.safe_load((STUDIES / "pseudo_rigid_disc.yaml").read_text())
    claims = [c for c in study["claims"] if "bracket" in c]
    names = {c["name"] for c in claims}
    for c in claims:
        if any(t not in names for t in c.get("trace", [])):
            c.pop("trace")
    model = load_system(SYSTEMS / "pseudo_rigid_disc.yaml")
    der = derive(model, ["lagrange_dalembert"])
    symbolic = check_model(model, claims, definitions=study["definitions"], derivation=der)
    import nhstudy.claims.bracket as bracket_claims
    monkeypatch.setattr(bracket_claims, "numeric", lambda env: True)
    numeric = check_model(model, claims, definitions=study["definitions"], derivation=der)
    assert len(claims) == 28
    assert all(r["method"] == "numeric" for r in numeric if r["verdict"] != "undetermined")
    assert [(r["name"], r["verdict"], r.get("typo")) for r in numeric] == \
           [(r["name"], r["verdict"], r.get("typo")) for r in symbolic]


def test_n_trailer_study(tmp_path):
    """Ten coordinates: the bracket claims (canonical relations, (2.35) identities) are confirmed,
    the one that forgets the coupling is refuted, and the numeric bracket agrees with
    Lagrange-d'Alembert as a formulation."""
    from nhstudy.pipeline.run import run_study
    out = tmp_path / "out"
    outcome = run_study(str(STUDIES / "n_trailer.yaml"), out_dir=out, formats=["json"], quiet=True)
    r = json.loads((out / "results.json").read_text())
    verdicts = {c["name"]: c["verdict"] for c in r["claims"]}
    assert verdicts.pop("[th0, dot(th0)] = -1/(J0 + m0 a^2)") == "refuted"
    assert set(verdicts.values()) == {"confirmed"} and len(verdicts) == 13
    assert all(c["method"] == "numeric" and c["measured"] < 1e-12 for c in r["claims"] if c["verdict"] == "confirmed")
    assert r["formulations"]["bracket"]["status"].startswith("numeric")
    assert r["formulations"]["bracket"]["max_disagreement"] < 1e-12
    assert outcome is not None


def test_numeric_bracket_is_cached_per_parameter_values():
    model = load_system(SYSTEMS / "knife_edge.yaml")
    assert numeric_bracket(model) is numeric_bracket(model)
    other = numeric_bracket(model, {"J": 2.0})
    assert other is not numeric_bracket(model)
    x = np.array([0.1, 0.2, 0.3, np.cos(0.3), np.sin(0.3), 0.5])
    # [phi, dot(phi)] = -1/J (the metric is diagonal): the parameter value is the one asked for
    assert abs(other.poisson("phi", "dot(phi)", 0.0, x) + 0.5) < 1e-15
    assert abs(numeric_bracket(model).poisson("phi", "dot(phi)", 0.0, x) + 1.0) < 1e-15
