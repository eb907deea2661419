"""The README's study example is a valid study (its claims and equilibria included)."""
import pathlib

from nhstudy.study.load import load_study

README = pathlib.Path(__file__).resolve().parent.parent / "README.md"


def test_readme_study_example_validates(tmp_path):
    text = README.read_text()
    start = text.index("```yaml", text.index("## A study file")) + len("```yaml")
    block = text[start:text.index("```", start)]
    p = tmp_path / "readme_study.yaml"
    p.write_text(block.replace("system: ../systems/knife_edge.yaml", "system: knife_edge"))
    study = load_study(p)
    assert [s.name for s in study.simulations] == ["spin", "fan"]
    assert not study.simulations[0].is_ensemble
    fan = study.simulations[1]
    assert len(fan.members) == 26 and fan.plot == "phi" and fan.members[-1]["dot(phi)"] == 3.0
    assert study.model.name == "knife_edge"
