"""Broken and hostile system files: every problem reported, with file, YAML path, line, found/expected."""
import os
import pathlib

import pytest
import yaml
from click.testing import CliRunner

from nhstudy.cli.commands import main
from nhstudy.core.errors import InputError
from nhstudy.input.model import load_system

BAD = pathlib.Path(__file__).parent.parent / "bad_inputs"
EXPECTED = yaml.safe_load((BAD / "expected.yaml").read_text())
SYSTEMS = pathlib.Path(__file__).resolve().parents[2] / "systems"


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_bad_input_message(name):
    with pytest.raises(InputError) as exc:
        load_system(BAD / name)
    text = str(exc.value)
    assert str(BAD / name) in text
    for piece in EXPECTED[name]:
        assert piece in text, f"{piece!r} not in:\n{text}"


def test_catalogue_is_complete():
    files = {p.name for p in BAD.glob("*.yaml")} - {"expected.yaml"}
    assert files == set(EXPECTED)


def test_many_problems_are_reported_together():
    with pytest.raises(InputError) as exc:
        load_system(BAD / "many_problems.yaml")
    assert len(exc.value.problems) >= 6


@pytest.mark.parametrize("name", ["hostile_import.yaml", "yaml_tag.yaml"])
def test_hostile_file_exits_2_and_has_no_effect(name, tmp_path):
    marker = pathlib.Path("/tmp/nhstudy_pwned")
    marker.unlink(missing_ok=True)
    result = CliRunner().invoke(main, ["validate", str(BAD / name)])
    assert result.exit_code == 2
    assert not marker.exists()
    result = CliRunner().invoke(main, ["derive", str(BAD / name)])
    assert result.exit_code == 2
    assert not marker.exists()


@pytest.mark.parametrize("good", sorted(p.name for p in SYSTEMS.glob("*.yaml")))
def test_bundled_systems_validate(good):
    result = CliRunner().invoke(main, ["validate", str(SYSTEMS / good)])
    assert result.exit_code == 0, result.output


def test_valid_twin_of_two_branches_loads(tmp_path):
    # the same circle written as the branch the user means is accepted
    p = tmp_path / "upper.yaml"
    p.write_text((BAD / "eliminate_two_branches.yaml").read_text().replace(
        "x**2 + y**2 - l**2", "y - sqrt(l**2 - x**2)"))
    model = load_system(p)
    assert str(model.eliminated["y"]) == "sqrt(l**2 - x**2)"


def test_parameter_override_unknown_name():
    with pytest.raises(InputError, match="unknown parameter 'mm'.*did you mean 'm'"):
        load_system(SYSTEMS / "knife_edge.yaml", parameters={"mm": 2})
    model = load_system(SYSTEMS / "knife_edge.yaml", parameters={"m": 2})
    assert model.parameter_values["m"] == 2.0


def test_bundled_name_resolves():
    assert load_system("knife_edge").name == "knife_edge"
    with pytest.raises(InputError, match="no such system file"):
        load_system("no_such_system_here")
