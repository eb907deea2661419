"""Invalid claim specifications: each is reported with the file, the YAML path and what was expected;
every problem of a section is collected before anything is raised. Each has a valid twin."""
import pathlib

import pytest

from nhstudy.claims import check_model, validate
from nhstudy.core.errors import InputError, Problems, load_yaml
from nhstudy.input.model import load_system

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def knife():
    return load_system(ROOT / "systems" / "knife_edge.yaml")


def problems_of(tmp_path, text):
    p = tmp_path / "study.yaml"
    p.write_text("system: " + str(ROOT / "systems" / "knife_edge.yaml") + "\n" + text)
    doc = load_yaml(p)
    P = Problems(doc)
    validate(doc.data.get("claims"), P, doc.data, "claims")
    return [str(x) for x in P.items]


VALID = """
definitions: {v: dot(x)*cos(phi) + dot(y)*sin(phi)}
equilibria: [{name: belt}]
claims:
  - {name: a, rate: v, equals: 0}
  - {name: b, matrix: mass_matrix, equals: [[m, 0, 0], [0, m, 0], [0, 0, J]]}
  - {name: c, value: dot(x), at: belt, equals: 1, tol: 1.0e-6}
  - {name: d, stability: belt, equals: unstable, for: most, range: [0.1, 0.2]}
  - {name: e, hamilton_jacobi: a1*x - a1**2*t/2, constants: [a1], generates: true}
  - {name: f, solution: {x: t, y: 0, phi: 0}, constants: []}
  - {name: g, bracket: [x, dot(x)], equals: 0, type: poisson}
  - {name: h, integral: turning_rate, must_hold: true, source: "(130)"}
"""

CASES = [
    ("  - {name: a, rate: v, equls: 0}\n", ["claims[0]: required key 'equals' is missing",
                                          "claims[0].equls: unknown key 'equls' (did you mean 'equals'?)"]),
    ("  - {name: a, rat: v, equals: 0}\n", ["claims[0]: found no claim kind (found the key 'rat' (did you mean "
                                          "'rate'?))"]),
    ("  - {name: a, rate: vv, equals: 0}\n", ["claims[0].rate: undeclared name(s) vv", "(did you mean 'v'?)"]),
    ("  - {name: a, rate: 'x +', equals: 0}\n", ["claims[0].rate: syntax error"]),
    ("  - {name: a, rate: __import__('os'), equals: 0}\n", ["claims[0].rate: unknown function '__import__'"]),
    ("  - {name: a, rate: x, equals: 0, rate2: 1}\n", ["claims[0].rate2: unknown key 'rate2'"]),
    ("  - {name: a, rate: x, integral: x, equals: 0}\n", ["claims[0]: found several kinds rate, integral"]),
    ("  - {name: a, rate: x, equals: 0}\n  - {name: a, rate: y, equals: 0}\n",
     ["claims[1].name: claim name 'a' is used twice"]),
    ("  - {rate: x, equals: 0}\n", ["claims[0]: required key 'name' is missing"]),
    ("  - {name: a, matrix: mass_matrx, equals: 0}\n", ["claims[0].matrix: found 'mass_matrx'; expected one of",
                                                      "(did you mean 'mass_matrix'?)"]),
    ("  - {name: a, matrix: mass_matrix, equals: [[m, 0], [0, m]]}\n",
     ["claims[0].equals: mass_matrix is 3 x 3 (coordinates x, y, phi)"]),
    ("  - {name: a, matrix: forces, equals: {z: 0}}\n", ["claims[0].equals.z: 'z' is not an entry of forces"]),
    ("  - {name: a, matrix: energy, equals: [1, 2]}\n", ["energy is a scalar"]),
    ("  - {name: a, value: x, at: nowhere, equals: 0}\n", ["claims[0].at: 'nowhere' is not an equilibrium"]),
    ("  - {name: a, value: x, at: belt, equals: 0, tol: -1}\n", ["claims[0].tol: found -1; expected a positive"]),
    ("  - {name: a, stability: belt, equals: wobbly}\n", ["claims[0].equals: found 'wobbly'; expected one of"]),
    ("  - {name: a, stability: belt, equals: stable, range: [2, 1]}\n", ["claims[0].range: found [2, 1]"]),
    ("  - {name: a, stability: belt, equals: stable, for: every}\n", ["claims[0].for: found 'every'"]),
    ("  - {name: a, solution: {x: t}, constants: []}\n", ["claims[0].solution: the closed form must give every "
                                                         "coordinate left after elimination; missing y, phi"]),
    ("  - {name: a, solution: {x: y, y: 0, phi: 0}}\n", ["claims[0].solution.x: a closed form is a function of t"]),
    ("  - {name: a, solution: {x: t, y: 0, phi: dot(x)}}\n", ["claims[0].solution.phi: dot(...) is not allowed"]),
    ("  - {name: a, hamilton_jacobi: a1*x, constants: [m]}\n", ["claims[0].constants: m already name(s)"]),
    ("  - {name: a, hamilton_jacobi: a1*x}\n", ["claims[0].hamilton_jacobi: undeclared name(s) a1"]),
    ("  - {name: a, bracket: [x], equals: 0}\n", ["claims[0].bracket: found ['x']; expected two functions"]),
    ("  - {name: a, bracket: [x, y], equals: 0, type: dirac}\n", ["claims[0].type: found 'dirac'"]),
    ("  - {name: a, rate: x, equals: 0, must_hold: yes please}\n", ["claims[0].must_hold: found 'yes please'"]),
    ("  - {name: a, rate: x, equals: 0, assume: {q: 1}}\n", ["claims[0].assume.q: 'q' is not a parameter"]),
    ("  - {name: a, rate: x, equals: 0, assume: {m: x}}\n", ["claims[0].assume.m: may use parameters only"]),
    ("  - 3\n", ["claims[0]: found 3; expected a mapping"]),
]


def test_valid_section_has_no_problems(tmp_path):
    assert problems_of(tmp_path, VALID) == []


@pytest.mark.parametrize("claims, messages", CASES)
def test_invalid_claim(tmp_path, claims, messages):
    text = "equilibria: [{name: belt}]\ndefinitions: {v: dot(x)}\nclaims:\n" + claims
    found = problems_of(tmp_path, text)
    assert found, "expected a problem"
    joined = "\n".join(found)
    for m in messages:
        assert m in joined, joined
    assert all(str(tmp_path / "study.yaml") in f for f in found)   # every message names the file


def test_problems_are_collected_then_raised_once(tmp_path):
    found = problems_of(tmp_path, "claims:\n  - {name: a, rate: vv, equals: 0}\n  - {name: b, rat: x}\n")
    assert len(found) == 2


def test_line_numbers(tmp_path):
    found = problems_of(tmp_path, "claims:\n  - name: a\n    rate: x\n    equls: 0\n")
    assert any(":5: claims[0].equls" in f for f in found), found   # line 5 of the file (system: is line 1)


@pytest.mark.parametrize("defs, message", [
    ("{x: 1}", "definitions.x: 'x' is already a coordinate or parameter"),
    ("{turning_rate: 1}", "definitions.turning_rate: 'turning_rate' is already an invariant"),
    ("{a: b, b: a}", "is defined in terms of itself"),
    ("{a: zz}", "definitions.a: undeclared name(s) zz"),
    ("{a: 'x +'}", "definitions.a: syntax error"),
    ("[a]", "definitions: found list; expected a mapping"),
])
def test_invalid_definitions(tmp_path, defs, message):
    found = problems_of(tmp_path, f"definitions: {defs}\nclaims:\n  - {{name: a, rate: x, equals: dot(x)}}\n")
    assert any(message in f for f in found), found


def test_claims_not_a_list(tmp_path):
    found = problems_of(tmp_path, "claims: {name: a}\n")
    assert any("claims: found dict; expected a list of claims" in f for f in found)


def test_check_model_raises_input_error(knife):
    with pytest.raises(InputError) as err:
        check_model(knife, [{"name": "a", "rate": "nope", "equals": 0}])
    assert "claims[0].rate: undeclared name(s) nope" in str(err.value)
