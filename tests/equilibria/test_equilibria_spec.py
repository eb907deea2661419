"""Validation of a study's ``equilibria:`` list: each invalid entry next to its valid twin."""
from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from nhstudy import load_system
from nhstudy.equilibria import validate
from nhstudy.core.errors import Document, Problems

DISC = Path(__file__).resolve().parents[2] / "systems" / "pseudo_rigid_disc.yaml"

VALID = {
    "name": "conveyor_belt",
    "symmetries": ["x_translation", "body_rotation"],
    "pin": {"x": 0, "f": 0, "g": 0},
    "guess": {"e": 1, "h": 1, "dot(x)": 1},
    "omega": {"x_translation": 1},
    "family": {"name": "rho8", "expr": "sqrt(g**2 + h**2)", "values": {"from": 0.3, "to": 0.7, "num": 5}},
}


@pytest.fixture(scope="module")
def model():
    return load_system(DISC)


def _check(model, entries):
    data = {"equilibria": entries}
    P = Problems(Document(Path("study.yaml"), data, {}))
    specs = validate(entries, P, data, "equilibria", model=model)
    return specs, [str(p) for p in P.items]


def _with(**changes):
    import copy
    entry = copy.deepcopy(VALID)
    for k, v in changes.items():
        if v is None:
            entry.pop(k, None)
        else:
            entry[k] = v
    return entry


def test_valid_entry_passes(model):
    specs, problems = _check(model, [VALID, {"name": "rest", "pin": {"x": 0}, "guess": {"e": 1, "h": 1}}])
    assert problems == []
    belt, rest = specs
    assert belt.relative and belt.symmetries == ("x_translation", "body_rotation")
    assert belt.guess_velocity == {"x": 1.0} and belt.family.values == (0.3, 0.4, 0.5, 0.6, 0.7)
    assert not rest.relative and rest.pin == {"x": 0.0}


@pytest.mark.parametrize("entry, path, words", [
    (_with(symmetries=["x_translation", "body_rotaton"]), "equilibria[0].symmetries[1]",
     ["'body_rotaton' is not a symmetry", "did you mean 'body_rotation'"]),
    (_with(pin={"x": 0, "q": 0}), "equilibria[0].pin.q", ["'q' is not a coordinate"]),
    (_with(pin={"y": 0}), "equilibria[0].pin.y", ["eliminated", "give the free coordinates"]),
    (_with(guess={"e": 1, "hh": 1}), "equilibria[0].guess.hh", ["'hh' is not a coordinate", "did you mean 'h'"]),
    (_with(guess={"e": "one"}), "equilibria[0].guess.e", ["found 'one'; expected a number"]),
    (_with(family={"name": "rho8", "expr": "sqrt(g**2)", "parameter": "mu",
                   "values": {"from": 0, "to": 1, "num": 3}}), "equilibria[0].family", ["exactly one of expr"]),
    (_with(family={"name": "rho8", "expr": "sqrt(g**2 + k**2)", "values": {"from": 0, "to": 1, "num": 3}}),
     "equilibria[0].family.expr", ["undeclared name 'k'"]),
    (_with(family={"name": "m", "parameter": "mass", "values": {"from": 0, "to": 1, "num": 3}}),
     "equilibria[0].family.parameter", ["expected one of the system's parameters"]),
    (_with(family={"name": "rho8", "expr": "h", "values": {"from": 0.3, "to": 0.3, "num": 3}}),
     "equilibria[0].family.values", ["expected a range"]),
    (_with(family={"name": "rho8", "expr": "h", "values": {"from": 0.3, "to": 0.7, "num": 1}}),
     "equilibria[0].family.values.num", ["expected a whole number from 2"]),
    (_with(family={"name": "rho8", "expr": "h", "values": {"from": 0.3, "to": 0.7}}),
     "equilibria[0].family.values", ["required key 'num' is missing"]),
    (_with(family={"name": "rho8", "expr": "h", "values": {"from": 0.3, "to": 0.7, "num": 3}, "start": 2}),
     "equilibria[0].family.start", ["outside values"]),
    (_with(omega={"y_translation": 1}), "equilibria[0].omega.y_translation", ["not one of this entry's symmetries"]),
    (_with(tolerance=-1), "equilibria[0].tolerance", ["between 0 and 1"]),
    (_with(kind="relative"), "equilibria[0].kind", ["expected one of equilibrium, relative_equilibrium"]),
    (_with(guesss={"e": 1}), "equilibria[0].guesss", ["unknown key 'guesss'", "did you mean 'guess'"]),
    (_with(name=None), "equilibria[0]", ["required key 'name' is missing"]),
])
def test_invalid_entry_is_reported_with_path_and_reason(model, entry, path, words):
    specs, problems = _check(model, [entry])
    assert specs == ()
    hits = [p for p in problems if f"study.yaml: {path}:" in p]
    assert hits, problems
    for w in words:
        assert any(w in h for h in hits), (w, hits)


def test_plain_equilibrium_refuses_velocities(model):
    entry = {"name": "rest", "guess": {"e": 1, "dot(x)": 1},
             "family": {"name": "s", "expr": "dot(e)", "values": {"from": 0, "to": 1, "num": 3}}}
    _, problems = _check(model, [entry])
    assert any("equilibria[0].guess.dot(x)" in p and "velocities are zero" in p for p in problems)
    assert any("equilibria[0].family.expr" in p and "velocities are zero" in p for p in problems)


def test_all_problems_are_collected_and_names_must_be_unique(model):
    _, problems = _check(model, [_with(pin={"q": 0}, guess={"z": 1}), dict(VALID)])
    assert any("pin.q" in p for p in problems) and any("guess.z" in p for p in problems)
    assert any("equilibria[1].name" in p and "used twice" in p for p in problems)


def test_study_file_with_bad_equilibria_fails_validation_with_line_numbers(tmp_path, model):
    from nhstudy.core.errors import InputError, load_yaml
    text = yaml.safe_dump({"equilibria": [_with(symmetries=["spin"])]}, sort_keys=False)
    path = tmp_path / "s.yaml"
    path.write_text(text)
    doc = load_yaml(path)
    P = Problems(doc)
    validate(doc.data["equilibria"], P, doc.data, "equilibria", model=model)
    with pytest.raises(InputError) as info:
        P.raise_if_any()
    msg = str(info.value)
    assert "s.yaml:" in msg and "equilibria[0].symmetries[0]" in msg and "'spin' is not a symmetry" in msg
    assert any(p.line is not None for p in info.value.problems)
