"""`must_hold: true` turns a refuted claim into a failed run (exit status 1); without it a refuted
claim is a finding and the run passes. Run through the real pipeline (nhstudy.pipeline.run.run_study)."""
import json
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]

STUDY = """title: must_hold
system: {system}
report: {{formats: [json]}}
claims:
  - name: turning rate is constant          # phi'' = 0: the constraint force exerts no torque
    rate: dot(phi)
    equals: 0
    must_hold: true
  - name: x velocity is constant            # false: x'' = -phi' v sin(phi) on the constraint
    rate: dot(x)
    equals: 0
    must_hold: {must}
"""


@pytest.mark.parametrize("must, code", [("false", 0), ("true", 1)])
def test_must_hold_flips_the_run(tmp_path, must, code):
    run = pytest.importorskip("nhstudy.pipeline.run")
    p = tmp_path / "s.yaml"
    p.write_text(STUDY.format(system=ROOT / "systems" / "knife_edge.yaml", must=must))
    out = run.run_study(str(p), out_dir=tmp_path / "out", formats=["json"], quiet=True)
    res = json.loads((tmp_path / "out" / "results.json").read_text())
    verdicts = [c["verdict"] for c in res["claims"]]
    assert verdicts == ["confirmed", "refuted"]
    assert [c["failed"] for c in res["claims"]] == [False, must == "true"]
    assert out.exit_code == code and res["passed"] is (code == 0)
