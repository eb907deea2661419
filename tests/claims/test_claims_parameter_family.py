"""A value claim at a located stability change of a family that follows a parameter: the claim's
expression is evaluated with the parameter at the change (a bead on a hoop turning at Omega about its
vertical diameter: the bottom loses stability at Omega^2 = g/R, a hand derivation — the linearization
of R theta'' = (R Omega^2 cos(theta) - g) sin(theta) at theta = 0). The study's own Omega (3) was
used before, so that a right claim was refuted."""
from __future__ import annotations

import json

from nhstudy.pipeline.run import run_study

SYSTEM = """name: bead_hoop
title: Bead on a hoop turning at a constant rate about its vertical diameter
parameters:
  m: {value: 0.1}
  R: {value: 0.5}
  g: {value: 9.81}
  Omega: {value: 3.0}
coordinates: [theta]
kinetic: m/2*(R**2*dot(theta)**2 + R**2*Omega**2*sin(theta)**2)
potential: -m*g*R*cos(theta)
"""

STUDY = """title: the bottom of a turning hoop
system: hoop.yaml
equilibria:
  - name: bottom
    kind: equilibrium
    guess: {theta: 0}
    family: {name: rate, parameter: Omega, values: {from: 1.0, to: 8.0, num: 15}}
claims:
  - {name: right, value: Omega, at: bottom, change: to_unstable, equals: sqrt(g/R), tol: 1.0e-6}
  - {name: the study's rate, value: Omega, at: bottom, change: to_unstable, equals: 3, tol: 1.0e-6}
  - {name: in the claim's words, value: Omega**2*R/g, at: bottom, change: any, equals: 1, tol: 1.0e-6}
"""


def test_a_change_along_a_parameters_family_has_the_parameter_at_the_change(tmp_path):
    (tmp_path / "hoop.yaml").write_text(SYSTEM)
    (tmp_path / "study.yaml").write_text(STUDY)
    run_study(str(tmp_path / "study.yaml"), out_dir=tmp_path / "out", formats=["json"], quiet=True)
    claims = {c["name"]: c for c in json.loads((tmp_path / "out" / "results.json").read_text())["claims"]}
    assert claims["right"]["verdict"] == "confirmed", claims["right"]["detail"]
    assert abs(claims["right"]["value"] - (9.81 / 0.5) ** 0.5) < 1e-6
    assert claims["the study's rate"]["verdict"] == "refuted"
    assert claims["in the claim's words"]["verdict"] == "confirmed", claims["in the claim's words"]["detail"]
