"""Drift measured at every accepted step, not only at the samples (issue 11, "The driver")."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from nhstudy import derive, load_system
from nhstudy.checks.drift import constraint_drift, energy_drift
from nhstudy.numeric import compile as compile_eq
from nhstudy.simulate import SimSystem, initial_state, integrate
from nhstudy.simulate.stepdrift import drift_where
from nhstudy.simulate.spec import SimulationSpec

PENDULUM = """\
name: pendulum
title: A plain pendulum (its energy error under a loose RK45 oscillates with the swing)
parameters: {g: 1}
coordinates: [th]
kinetic: dot(th)**2/2
potential: -g*cos(th)
"""


@pytest.fixture(scope="module")
def pendulum(tmp_path_factory):
    p = tmp_path_factory.mktemp("sys") / "pendulum.yaml"
    p.write_text(PENDULUM)
    return compile_eq(derive(load_system(p), ["lagrange_dalembert"]).primary)


def _spec(**kw):
    base = dict(name="s", initial={}, t_end=20.0, method="RK45", rtol=1e-4, atol=1e-6, samples=3)
    base.update(kw)
    return SimulationSpec(**base)


def _independent_step_drift(problem, spec, x0):
    """scipy's solve_ivp with the same method and tolerances steps exactly as the driver's solver;
    the energy error evaluated at each of its accepted steps, one state at a time."""
    system = SimSystem(problem)
    sol = solve_ivp(system.F, (0.0, spec.t_end), np.append(x0, 0.0), method=spec.method, rtol=spec.rtol,
                    atol=spec.atol)
    E = np.array([problem.energy(t, y[:-1]) for t, y in zip(sol.t, sol.y.T)])
    err = np.abs(E - E[0] - sol.y[-1]) / max(1.0, abs(E[0]))
    return float(err.max()), len(sol.t) - 1


def test_a_drift_peak_between_samples_is_found_at_the_steps(pendulum):
    # three samples, t = 0, 3.5, 7: the energy error peaks in between (1.33 times the samples' largest)
    spec = _spec(t_end=7.0)
    x0 = initial_state(pendulum, {"th": 2.0, "dot(th)": 0.0})
    res = integrate(pendulum, spec, x0)
    assert res.ok and len(res.t) == 3
    figure, E, series = energy_drift(pendulum, res)
    at_samples = float(series.max())
    independent, nsteps = _independent_step_drift(pendulum, spec, x0)
    assert res.extra["step_drift"]["steps"] == nsteps
    assert figure > 1.2 * at_samples                # the samples alone miss the peak
    assert figure == pytest.approx(independent, rel=1e-12, abs=1e-300)
    assert drift_where(res) == f"every accepted step ({nsteps} steps) and every sample (3 samples)"


def test_with_many_samples_the_steps_add_nothing_the_samples_miss_by_much(pendulum):
    # the twin: with dense samples the two agree closely (the maximum over steps and samples is
    # at least the samples' and at most a little above)
    spec = _spec(samples=4000)
    x0 = initial_state(pendulum, {"th": 2.0, "dot(th)": 0.0})
    res = integrate(pendulum, spec, x0)
    figure, _, series = energy_drift(pendulum, res)
    assert series.max() <= figure <= 1.5 * series.max()


def test_constraint_drift_is_measured_at_the_steps(tmp_path):
    from pathlib import Path
    p = compile_eq(derive(load_system(Path(__file__).parent.parent / "systems" / "cartesian_pendulum.yaml"),
                          ["lagrange_dalembert"]).primary)
    x0 = initial_state(p, {"x": 0.6, "y": -0.8, "dot(x)": 0.0})
    spec = _spec(t_end=10.0, rtol=1e-5, atol=1e-7)
    res = integrate(p, spec, x0)
    cd, pos, vel = constraint_drift(p, res)
    sd = res.extra["step_drift"]
    assert cd["position"] == max(float(np.abs(pos).max()), sd["position"])
    assert cd["velocity"] == max(float(np.abs(vel).max()), sd["velocity"])
    # independently: the residuals at solve_ivp's steps
    sol = solve_ivp(SimSystem(p).F, (0.0, 10.0), np.append(x0, 0.0), method="RK45", rtol=1e-5, atol=1e-7)
    ind = max(float(np.max(np.abs(p.position_residuals(t, y[:-1])))) for t, y in zip(sol.t, sol.y.T))
    assert sd["position"] == pytest.approx(ind, rel=1e-12)
