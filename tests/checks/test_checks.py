"""Checks: energy balance with the work of the forces, time dependence, formulation agreement, solutions."""
from __future__ import annotations

import math

import numpy as np
import pytest

from nhstudy import derive, load_system
from nhstudy.checks.drift import balance_note, check_record, energy_drift, explicit_time, formulation_agreement
from nhstudy.numeric import compile as compile_eq
from nhstudy.simulate import initial_state, integrate, random_admissible_states
from nhstudy.checks.solutions import symbolic_residual
from nhstudy.input.expr import parse
from nhstudy.simulate.spec import SimulationSpec, SolutionSpec


def spec(**kw):
    base = dict(name="s", initial={}, t_end=10.0, method="DOP853", rtol=1e-11, atol=1e-12, samples=400)
    base.update(kw)
    return SimulationSpec(**base)


@pytest.fixture(scope="module")
def knife_derivation():
    return derive(load_system("knife_edge"))


def test_energy_balance_includes_the_work_of_time_varying_forces():
    p = compile_eq(derive(load_system("cart_pendulum", {"F": 0.5, "F_amp": 0.3, "w_F": 2.0, "T": 0.1,
                                                         "T_amp": 0.05, "w_T": 3.0}), ["lagrange_dalembert"]).primary)
    x0 = initial_state(p, {"x1": 0, "theta2": 0.5, "dot(x1)": 0, "dot(theta2)": 0})
    r = integrate(p, spec(), x0)
    drift, E, _ = energy_drift(p, r)
    assert np.max(np.abs(E - E[0])) > 1.0           # the twin: the energy alone is far from conserved
    assert drift < 1e-9                              # E - E(0) - W is, to the accuracy of the solve
    # W from the closed form of the constant force alone would miss the oscillating part:
    assert abs(r.W[-1] - (E[-1] - E[0])) < 1e-8


DRIVEN = "name: driven\ncoordinates: [x]\nparameters: {k: 1}\nkinetic: dot(x)**2/2\n" \
         "potential: k*(1 + cos(t)/2)*x**2/2\n"


def test_explicit_time_dependence_enters_the_balance(tmp_path):
    # dE/dt = dV/dt|explicit = -k sin(t) x^2 / 4 on motions: W integrates it
    path = tmp_path / "driven.yaml"
    path.write_text(DRIVEN)
    eq = derive(load_system(path)).primary
    assert explicit_time(eq) is None and "explicit time dependence" in balance_note(eq)
    p = compile_eq(eq)
    r = integrate(p, spec(), np.array([1.0, 0.0]))
    drift, E, _ = energy_drift(p, r)
    assert np.max(np.abs(E - E[0])) > 0.05          # the twin: E alone is not conserved
    assert drift < 1e-9


def test_affine_constraint_forces_do_work_and_enter_the_balance(tmp_path):
    # a knife edge on a conveyor: the blade's side velocity is v0, so the constraint force does work
    path = tmp_path / "conveyor.yaml"
    path.write_text("name: conveyor\ncoordinates: [x, y, phi]\nparameters: {v0: 0.5}\n"
                    "kinetic: (dot(x)**2 + dot(y)**2 + dot(phi)**2)/2\nconstraints:\n  nonholonomic:\n"
                    "    - name: side\n      expr: dot(x)*sin(phi) - dot(y)*cos(phi) - v0\n")
    eq = derive(load_system(path), ["lagrange_dalembert"]).primary
    assert "affine constraint forces" in balance_note(eq)
    p = compile_eq(eq)
    x0 = initial_state(p, {"x": 0, "y": 0, "phi": 0, "dot(x)": 1, "dot(phi)": 1})
    r = integrate(p, spec(), x0)
    drift, E, _ = energy_drift(p, r)
    assert np.max(np.abs(E - E[0])) > 0.05
    assert drift < 1e-9


def test_a_kinetic_energy_with_a_linear_term_balances_its_energy_function(tmp_path):
    # L = (x' + w t)^2/2: h = x' dL/dx' - L = (x'^2 - w^2 t^2)/2, and dh/dt = -dL/dt = -w (x' + w t).
    # From x' = 1 the motion keeps x' + w t = 1: h(t) = (1 - 2 w t)/2 changes, W(t) = -w t, and
    # h - h(0) - W = 0
    import sympy as sp
    from nhstudy.input.expr import parse
    path = tmp_path / "frame.yaml"
    path.write_text("name: frame\ncoordinates: [x]\nparameters: {w: 1}\nkinetic: (dot(x) + w*t)**2/2\n")
    eq = derive(load_system(path)).primary
    assert explicit_time(eq) is None
    assert sp.simplify(eq.energy - parse("(dot(x)**2 - w**2*t**2)/2")) == 0
    assert "energy function" in eq.energy_kind
    assert "explicit time dependence of the Lagrangian" in balance_note(eq)
    p = compile_eq(eq)
    r = integrate(p, spec(), initial_state(p, {"x": 0, "dot(x)": 1}))
    drift, E, _ = energy_drift(p, r)
    assert np.max(np.abs(E - E[0])) > 0.05
    assert drift < 1e-9


def test_check_record_pass_and_fail():
    assert check_record("a", 1e-12, 1e-9)["passed"] is True
    assert check_record("a", 1e-6, 1e-9)["passed"] is False
    assert check_record("a", float("nan"), 1e-9)["passed"] is False


def test_formulations_agree_and_a_different_field_is_caught(knife_derivation):
    der = knife_derivation
    values = der.model.parameter_values          # explicitly, as the pipeline does
    problems = {k: compile_eq(e, values) for k, e in der.equations.items()}
    ref = problems["lagrange_dalembert"]
    x_ref = np.array([0.0, 0.0, 0.3, 1.0, math.tan(0.3), 1.0])
    states = [x for _, x in random_admissible_states(ref, 6, seed=7, around=x_ref)]
    assert len(states) == 6
    for x in states:
        assert abs(ref.velocity_residuals(0.0, x)[0]) < 1e-13      # admissible
    dis = formulation_agreement(problems, states)
    assert "hamiltonian" in dis and max(dis.values()) < 1e-12
    # the invalid twin: a field with gravity along the slope (alpha = 0.3) disagrees at the same states
    other = compile_eq(der.equations["hamiltonian"], {"alpha": 0.3})
    assert formulation_agreement({"lagrange_dalembert": ref, "hamiltonian": other}, states)["hamiltonian"] > 1e-3


def _sol(expr, constants, t_end=5.0):
    return SolutionSpec(name="s", constants=constants, expr={k: parse(v) for k, v in expr.items()}, t_end=t_end)


def test_closed_form_residual_zero_and_its_twin(knife_derivation):
    eq = knife_derivation.primary
    good = symbolic_residual(eq, _sol({"phi": "w*t", "x": "v*sin(w*t)/w", "y": "v*(1 - cos(w*t))/w"},
                                      {"w": 0.7, "v": 2.0}))
    assert good["symbolic_residual"] == "0"
    # (100) without its constant: dot(x) = cos(phi) with the wrong speed factor in y breaks the constraint
    bad = symbolic_residual(eq, _sol({"phi": "w*t", "x": "sin(w*t)/w", "y": "2*(1 - cos(w*t))/w"}, {"w": 0.7}))
    assert bad["symbolic_residual"].startswith("constraint no_side_slip")
    assert bad["at_constants"] > 0.1


def test_closed_form_that_holds_only_at_the_study_parameters(knife_derivation):
    # on the inclined plane the flat-plane solution is wrong; at alpha = 0 (the default) it holds
    res = symbolic_residual(knife_derivation.primary, _sol({"phi": "w*t", "x": "sin(w*t)/w",
                                                            "y": "(1 - cos(w*t))/w"}, {"w": 1.0}))
    assert res["symbolic_residual"] == "0"
    assert "alpha" in res["general_residual"] and "alpha = 0" in res["holds_for"]
