"""The energy that motions conserve: T + V for a natural system, the energy function
h = u.dL/du - L when T has terms linear in the velocities or free of them (a rotating frame, a
driven hoop), checked against an inertial-frame twin and hand-derived integrals; per-simulation
thresholds; and a failed simulation never passes a drift check."""
import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from nhstudy import compile, derive, load_system
from nhstudy.cli.commands import main
from nhstudy.simulate import integrate
from nhstudy.simulate.spec import SimulationSpec

ROTATING = """
name: rotating_frame
title: a particle on two springs fixed in a frame turning at Omega, in the turning frame
parameters: {m: 1.3, k1: 2.0, k2: 0.5, Omega: 0.3}
coordinates: [xi, eta]
kinetic: m/2*((dot(xi) - Omega*eta)**2 + (dot(eta) + Omega*xi)**2)
potential: k1/2*xi**2 + k2/2*eta**2         # springs fixed in the turning frame
"""

INERTIAL = """
name: inertial_frame
title: the same particle in the inertial frame (the springs turn with t)
parameters: {m: 1.3, k1: 2.0, k2: 0.5, Omega: 0.3}
coordinates: [x, y]
kinetic: m/2*(dot(x)**2 + dot(y)**2)
potential: k1/2*(x*cos(Omega*t) + y*sin(Omega*t))**2 + k2/2*(-x*sin(Omega*t) + y*cos(Omega*t))**2
"""


def _sim(problem, x0, t_end=20.0):
    spec = SimulationSpec(name="s", initial={}, t_end=t_end, method="DOP853", rtol=1e-12, atol=1e-12, samples=401)
    return integrate(problem, spec, np.asarray(x0, float))


def test_rotating_frame_conserves_the_energy_function_like_its_inertial_twin(tmp_path):
    (tmp_path / "r.yaml").write_text(ROTATING)
    (tmp_path / "i.yaml").write_text(INERTIAL)
    rot = derive(load_system(tmp_path / "r.yaml")).primary
    ine = derive(load_system(tmp_path / "i.yaml")).primary
    assert "energy function" in rot.energy_kind and ine.energy_kind == "T + V"
    pr, pi = compile(rot), compile(ine)
    m, W = 1.3, 0.3
    # the same motion: at t = 0 the frames coincide; inertial velocity = rotating velocity + Omega x r
    xi, eta, dxi, deta = 1.0, 0.2, 0.1, 0.5
    r = _sim(pr, [xi, eta, dxi, deta])
    i = _sim(pi, [xi, eta, dxi - W * eta, deta + W * xi])
    c, s = np.cos(W * r.t), np.sin(W * r.t)
    X = r.X[:, 0] * c - r.X[:, 1] * s
    Y = r.X[:, 0] * s + r.X[:, 1] * c
    size = max(1.0, np.abs(i.X[:, :2]).max())
    assert np.abs(X - i.X[:, 0]).max() < 1e-9 * size and np.abs(Y - i.X[:, 1]).max() < 1e-9 * size
    h = np.array([pr.energy(t, x) for t, x in zip(r.t, r.X)])
    E = np.array([pi.energy(t, x) for t, x in zip(i.t, i.X)])
    Lz = m * (i.X[:, 0] * i.X[:, 3] - i.X[:, 1] * i.X[:, 2])
    # the turning springs do work: the inertial energy E = T + V and L_z change, but Jacobi's
    # integral E - Omega L_z is kept, and it is the rotating frame's energy function h
    assert np.ptp(E) > 1e-2 and np.ptp(Lz) > 1e-2
    assert np.abs(h - (E - W * Lz)).max() < 1e-10 * np.abs(E).max()
    assert np.ptp(h) < 1e-10 * max(1, abs(h[0]))
    # in the inertial frame the tool's balance E(t) - E(0) - W(t) (W the work of the explicit time
    # dependence) closes as well
    from nhstudy.checks.drift import energy_drift
    assert energy_drift(pi, i)[0] < 1e-9


HOOP = """
name: hoop
title: a bead on a hoop spun at Omega about the vertical (inertial frame, the hoop driven)
parameters: {m: 1, R: 0.5, g: 9.81, Omega: 6}
coordinates: [theta]
frames:
  hoop: {parent: N, rotate: {axis: z, angle: Omega*t}}
points:
  B: {position: [R*sin(theta), 0, -R*cos(theta)], frame: hoop}
particles:
  bead: {point: B, mass: m}
gravity: {vector: [0, 0, -g], frame: N}
"""


def test_driven_hoop_conserves_the_jacobi_integral_not_t_plus_v(tmp_path):
    # T = m/2 (R^2 theta'^2 + Omega^2 R^2 sin^2 theta) has a velocity-free part T0: the conserved
    # quantity is h = m/2 R^2 theta'^2 - m/2 Omega^2 R^2 sin^2 theta - m g R cos(theta)
    (tmp_path / "h.yaml").write_text(HOOP)
    eq = derive(load_system(tmp_path / "h.yaml")).primary
    assert "energy function" in eq.energy_kind
    p = compile(eq)
    res = _sim(p, [0.3, 0.0], t_end=10.0)
    m, R, g, W = 1, 0.5, 9.81, 6
    hand = [m / 2 * R ** 2 * x[1] ** 2 - m / 2 * W ** 2 * R ** 2 * math.sin(x[0]) ** 2 - m * g * R * math.cos(x[0])
            for x in res.X]
    tool = [p.energy(t, x) for t, x in zip(res.t, res.X)]
    assert np.abs(np.array(hand) - np.array(tool)).max() < 1e-12
    assert np.ptp(tool) < 1e-10
    T_plus_V = [m / 2 * R ** 2 * (x[1] ** 2 + W ** 2 * math.sin(x[0]) ** 2) - m * g * R * math.cos(x[0])
                for x in res.X]
    assert np.ptp(T_plus_V) > 1e-2


STUDY = """
title: thresholds per simulation, and a failed run
system: {system}
simulations:
  - name: good
    initial: {{theta: 0.3, dot(theta): 0}}
    t_end: 2
    method: RK23
    rtol: 1.0e-5
    atol: 1.0e-8
    checks: {{energy_drift: 1.0e-3}}
  - name: tight
    initial: {{theta: 0.3, dot(theta): 0}}
    t_end: 2
    method: DOP853
    rtol: 1.0e-12
    atol: 1.0e-12
checks: {{energy_drift: 1.0e-9}}
report: {{formats: [json]}}
"""


def test_thresholds_per_simulation(tmp_path):
    (tmp_path / "h.yaml").write_text(HOOP)
    (tmp_path / "s.yaml").write_text(STUDY.format(system="h.yaml"))
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["run", str(tmp_path / "s.yaml"), "--out", str(out), "--quiet"])
    r = json.loads((out / "results.json").read_text())
    checks = {c["name"]: c for c in r["checks"]}
    # RK23 at rtol 1e-5 is held to its own 1e-3, DOP853 to the study's 1e-9
    assert checks["energy_drift:good"]["limit"] == 1e-3 and checks["energy_drift:good"]["passed"] is True
    assert checks["energy_drift:tight"]["limit"] == 1e-9 and checks["energy_drift:tight"]["passed"] is True
    assert r["simulations"]["good"]["checks"] == {"energy_drift": 1e-3}
    assert result.exit_code == 0


SINGULAR = """
name: singular
title: a mass matrix m x^2 that vanishes at x = 0
parameters: {m: 1}
coordinates: [x]
kinetic: m/2*x**2*dot(x)**2
"""

SINGULAR_STUDY = """
title: a motion that reaches the singularity
system: singular.yaml
simulations:
  - name: broken
    initial: {x: 1, dot(x): -1}
    t_end: 2
checks: {energy_drift: 1.0e-9, constraint_drift: 1.0e-9}
report: {formats: [json]}
"""


def test_a_failed_simulation_never_passes_its_drift_checks(tmp_path):
    # x x' is constant (T conserved): x^2 = 1 - 2t reaches x = 0, where M = m x^2 is singular, at t = 1/2
    (tmp_path / "singular.yaml").write_text(SINGULAR)
    (tmp_path / "s.yaml").write_text(SINGULAR_STUDY)
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["run", str(tmp_path / "s.yaml"), "--out", str(out), "--quiet"])
    r = json.loads((out / "results.json").read_text())
    checks = {c["name"]: c for c in r["checks"]}
    sim = r["simulations"]["broken"]
    assert sim["status"] == "failed" and sim["t_stop"] == pytest.approx(0.5, abs=1e-3)
    assert checks["simulation:broken"]["passed"] is False
    for name in ("energy_drift:broken", "constraint_drift:broken"):
        assert checks[name]["passed"] is None and checks[name]["status"] == "not_applicable"
        assert "its drift is not a pass" in checks[name]["detail"]
    assert result.exit_code == 1


def test_a_simulation_threshold_that_is_not_a_number_is_refused(tmp_path):
    (tmp_path / "h.yaml").write_text(HOOP)
    text = STUDY.format(system="h.yaml").replace("checks: {energy_drift: 1.0e-3}", "checks: {energy_drift: tight}")
    (tmp_path / "s.yaml").write_text(text)
    result = CliRunner().invoke(main, ["validate", str(tmp_path / "s.yaml")])
    assert result.exit_code == 2
    assert "simulations[0].checks.energy_drift" in result.output
