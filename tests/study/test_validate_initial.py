"""`nhstudy validate` solves the simulations' initial velocities as `nhstudy run` does, so a study can
be checked in an editor loop without a run: the same located messages, nothing integrated."""
from __future__ import annotations

from click.testing import CliRunner

from nhstudy.cli.commands import main
from nhstudy.cli.validate import validate_file

# knife edge: dot(x) sin(phi) - dot(y) cos(phi) = 0; at phi = 0 it says dot(y) = 0
STUDY = """title: knife edge from rest at phi = 0
system: knife_edge
simulations:
  - name: ok
    initial: {{x: 0, y: 0, phi: 0, dot(x): 1, dot(phi): 1}}
    t_end: 1
  - name: spin
    initial: {{x: 0, y: 0, phi: 0, dot(x): 1, dot(y): {vy}, dot(phi): 1}}
    t_end: 1
  - name: heavier
    parameters: {{m: 2}}
    initial: {{x: 0, y: 0, phi: {phi}, dot(phi): 1}}
    t_end: 1
"""


def test_validate_finds_an_inconsistent_initial_velocity_with_its_line(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(STUDY.format(vy=1, phi=0))
    found = validate_file(p)
    assert len(found) == 2
    bad, under = found
    assert bad.path == "simulations[1].initial" and bad.line == 8 and bad.file == str(p)
    assert "inconsistent" in bad.message and "'no_side_slip'" in bad.message and "residual -1" in bad.message
    # a simulation with its own parameters is checked on its own compiled problem
    assert under.path == "simulations[2].initial" and under.line == 12
    assert "under-determined" in under.message and "give 1 more" in under.message


def test_its_valid_twin_validates(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(STUDY.format(vy=0, phi=0).replace("initial: {x: 0, y: 0, phi: 0, dot(phi): 1}",
                                                   "initial: {x: 0, y: 0, phi: 0, dot(x): 2, dot(phi): 1}"))
    assert validate_file(p) == []


def test_validate_and_run_word_it_the_same(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(STUDY.format(vy=1, phi=0))
    v = CliRunner().invoke(main, ["validate", str(p)])
    r = CliRunner().invoke(main, ["run", str(p), "--out", str(tmp_path / "out"), "--quiet"])
    assert v.exit_code == 2 and r.exit_code == 2
    line = f"{p}:8: simulations[1].initial: inconsistent: the given velocities violate the constraint 'no_side_slip'"
    assert line in v.output and line in r.output
    assert not (tmp_path / "out").exists()
