"""The non-holonomic bracket formulation (seed 002 §2.5) against Lagrange–d'Alembert and against
brackets derived by hand from the pulled-back symplectic form.

Hand derivations used below (pseudo-rigid disc, Q' = (x, e, f, g, h) after y = R rho,
rho = sqrt(g^2 + h^2)):
  T on TQ' = M/2 xdot^2 + M R^2/8 (edot^2 + fdot^2 + gdot^2 + hdot^2) + M R^2/2 (g gdot + h hdot)^2/rho^2,
  so the metric is K = diag(M, a, a) (+) (a I + b n n^T) with a = M R^2/4, b = M R^2, n = (g, h)/rho,
  and (a I + b n n^T)^-1 = (I - 4/5 n n^T)/a.  With w = dq ^ dp, p = K u, and the thesis's sign
  [f1, f2] = <df2 | X_f1> = f1_p f2_q - f1_q f2_p:
    [q^i, u^j] = -(K^-1)_ij  ->  [x, xdot] = -1/M, [e, edot] = [f, fdot] = -4/(M R^2),
    [g, gdot] = -4 (g^2 + 5 h^2)/(5 M R^2 rho^2),  [h, hdot] = -4 (5 g^2 + h^2)/(5 M R^2 rho^2),
    [g, hdot] = [h, gdot] = 16 g h/(5 M R^2 rho^2).
  For [gdot, hdot] write a gdot = p_g - phi g s, a hdot = p_h - phi h s, phi = 4/(5 rho^2),
  s = g p_g + h p_h; the terms in s cancel and a^2 [gdot, hdot] = phi (g p_h - h p_g)
  = phi a (g hdot - h gdot), so [gdot, hdot] = 16 (g hdot - h gdot)/(5 M R^2 rho^2).
  Nonholonomic brackets, with c = rho/R xdot - g edot - h fdot (the same D as the file's row):
    [x, c] = -rho/(M R), [x, tau*phi] = 0, [xdot, c] = 0, [xdot, tau*phi] = rho/(M R),
    S = [c, tau*phi] = 5 rho^2/(M R^2)  ->  {x, xdot} = -1/M + 1/(5 M) = -4/(5 M);
    [e, c] = 4 g/(M R^2), [edot, tau*phi] = -4 g/(M R^2) -> {e, edot} = -4/(M R^2) + 16 g^2/(5 M R^2 rho^2);
    [g, c] = [g, tau*phi] = 0 -> {g, gdot} = [g, gdot].
  Off D the bracket's base velocity is q' = u - K^-1 A^T (A K^-1 A^T)^-1 A u; for the disc's file
  row (xdot - R (g edot + h fdot)/rho), x' = xdot - c_file/5.
"""
import pathlib
import json
import textwrap

import numpy as np
import pytest
import sympy as sp

from nhstudy.derive import FORMULATIONS, calculate_accelerations, calculate_lagrange_dalembert, derive
from nhstudy.derive.bracket import (bracket_structure, calculate_bracket, jacobi_defect, nonholonomic_bracket,
                                    poisson_bracket, random_admissible_states)
from nhstudy.input.expr import ExprError, TIME, sym, vel
from nhstudy.input.model import load_system
from nhstudy.checks.symmetry import distribution_substitution

from conftest import SYSTEMS

SYSTEM_NAMES = ["cart_pendulum", "knife_edge", "pseudo_rigid_disc", "rolling_disk"]
DRAW = {"pseudo_rigid_disc": {"base": {"e": 1.0, "h": 1.0}, "spread": 0.3}}
# forces and an offset switched on, so that the projected force term is exercised
PARAMS = {"cart_pendulum": {"F": 1.3, "F_amp": 0.4, "T": 0.7, "T_amp": 0.2, "a": 0.1},
          "knife_edge": {"alpha": 0.3}, "pseudo_rigid_disc": {"mu": 1.7, "R": 0.9}}

M, R = sym("M"), sym("R")
e, f, g, h, x = (sym(c) for c in "efghx")
ed, fd, gd, hd, xd = (vel(c) for c in "efghx")
rho2 = g**2 + h**2


@pytest.fixture(scope="module")
def models():
    return {n: load_system(SYSTEMS / f"{n}.yaml", PARAMS.get(n)) for n in SYSTEM_NAMES}


@pytest.fixture(scope="module")
def pairs(models):
    return {n: (calculate_bracket(m), calculate_lagrange_dalembert(m)) for n, m in models.items()}


def _numeric(eq, values):
    subs = {sym(k): v for k, v in values.items()}
    args = (TIME,) + eq.state
    lam = lambda mat: sp.lambdify(args, mat.xreplace(subs), "numpy")  # noqa: E731
    return {k: lam(getattr(eq, k)) for k in ("qdot", "mass_matrix", "forcing", "constraint_matrix",
                                               "constraint_bias")}


def _vector_field(fns, eq, t, z):
    """(q', u') of M u' = f + A^T lambda, A u' + bias = 0, solved with numbers."""
    n, m = eq.n, eq.m
    Mm = np.array(fns["mass_matrix"](t, *z), float).reshape(n, n)
    rhs = np.array(fns["forcing"](t, *z), float).ravel()
    if m:
        A = np.array(fns["constraint_matrix"](t, *z), float).reshape(m, n)
        c = np.array(fns["constraint_bias"](t, *z), float).ravel()
        big = np.block([[Mm, A.T], [A, np.zeros((m, m))]])
        acc = np.linalg.solve(big, np.concatenate([rhs, -c]))[:n]
    else:
        acc = np.linalg.solve(Mm, rhs)
    qd = np.array(fns["qdot"](t, *z), float).ravel()
    return np.concatenate([qd, acc])


@pytest.mark.parametrize("name", SYSTEM_NAMES)
def test_bracket_agrees_with_lagrange_dalembert_numerically(name, models, pairs):
    model = models[name]
    eb, el = pairs[name]
    fb, fl = _numeric(eb, model.parameter_values), _numeric(el, model.parameter_values)
    states = random_admissible_states(model, 6, seed=11, **DRAW.get(name, {}))
    worst = 0.0
    for k, s in enumerate(states):
        z = [s[v.name] for v in eb.state]
        t = 0.37 * k
        yb, yl = _vector_field(fb, eb, t, z), _vector_field(fl, el, t, z)
        n = eb.n
        assert np.allclose(yb[:n], z[n:], rtol=0, atol=1e-12), "q' = u on the distribution"
        worst = max(worst, np.abs(yb - yl).max() / max(1.0, np.abs(yl).max()))
    assert worst < 1e-12


@pytest.mark.parametrize("name", ["knife_edge", "rolling_disk"])
def test_bracket_agrees_with_lagrange_dalembert_symbolically(name, models, pairs):
    eb, el = pairs[name]
    dist = distribution_substitution(el)
    acc = calculate_accelerations(el)
    for i in range(eb.n):
        assert sp.simplify((eb.qdot[i] - el.u[i]).xreplace(dist)) == 0
        assert sp.simplify((eb.forcing[i] - acc[i]).xreplace(dist)) == 0


def test_bracket_base_velocity_off_the_distribution_is_the_projection(models, pairs):
    """Invalid twin of q' = u: off D the bracket's x' is xdot - c/5 (hand-derived, see top)."""
    eb, _ = pairs["pseudo_rigid_disc"]
    rho = sp.sqrt(rho2)
    c_file = xd - R * (g * ed + h * fd) / rho
    assert sp.simplify(eb.qdot[0] - (xd - c_file / 5)) == 0
    assert sp.simplify(eb.qdot[0] - xd) != 0
    assert eb.qdot[3] == gd and eb.qdot[4] == hd       # g, h are free of the constraint


def test_disc_poisson_brackets_hand_derived(models):
    model = models["pseudo_rigid_disc"]
    hand = {
        ("x", "dot(x)"): -1 / M,
        ("e", "dot(e)"): -4 / (M * R**2),
        ("f", "dot(f)"): -4 / (M * R**2),
        ("g", "dot(g)"): -4 * (g**2 + 5 * h**2) / (5 * M * R**2 * rho2),
        ("h", "dot(h)"): -4 * (5 * g**2 + h**2) / (5 * M * R**2 * rho2),
        ("g", "dot(h)"): 16 * g * h / (5 * M * R**2 * rho2),
        ("h", "dot(g)"): 16 * g * h / (5 * M * R**2 * rho2),
        ("dot(g)", "dot(h)"): 16 * (g * hd - h * gd) / (5 * M * R**2 * rho2),
        ("x", "e"): 0, ("dot(x)", "dot(e)"): 0, ("e", "dot(g)"): 0, ("dot(e)", "dot(g)"): 0,
    }
    for (a, b), value in hand.items():
        got = poisson_bracket(model, a, b)
        assert sp.simplify(got - value) == 0, (a, b, got)
        assert sp.simplify(poisson_bracket(model, b, a) + value) == 0     # antisymmetry
    # the thesis's (3.67)-(3.70) print -1/(M R^2); the metric on TQ' gives other values
    assert sp.simplify(poisson_bracket(model, "e", "dot(e)") + 1 / (M * R**2)) != 0
    assert sp.simplify(poisson_bracket(model, "g", "dot(g)") + 1 / (M * R**2)) != 0


def test_disc_nonholonomic_brackets_hand_derived(models):
    model = models["pseudo_rigid_disc"]
    assert sp.simplify(nonholonomic_bracket(model, "x", "dot(x)") + sp.Rational(4, 5) / M) == 0   # (3.71)
    ee = -4 / (M * R**2) + 16 * g**2 / (5 * M * R**2 * rho2)                                        # (3.78)
    assert sp.simplify(nonholonomic_bracket(model, "e", "dot(e)") - ee) == 0
    gg = -4 * (g**2 + 5 * h**2) / (5 * M * R**2 * rho2)
    assert sp.simplify(nonholonomic_bracket(model, "g", "dot(g)") - gg) == 0
    # the thesis's (3.86) {g, gdot} = -4/(M R^2) is not what the reduced metric gives
    assert sp.simplify(nonholonomic_bracket(model, "g", "dot(g)") + 4 / (M * R**2)) != 0
    # the constraint function is a Casimir of the nonholonomic bracket (on D), not of [ , ]
    c = "sqrt(g**2 + h**2)/R*dot(x) - g*dot(e) - h*dot(f)"
    dist = distribution_substitution(model)
    for z in ("x", "dot(e)", "dot(g)"):
        assert sp.simplify(nonholonomic_bracket(model, z, c).xreplace(dist)) == 0
    assert sp.simplify(poisson_bracket(model, "x", c)) != 0


def test_disc_matrix_A_of_2_31(models, pairs):
    bs = bracket_structure(models["pseudo_rigid_disc"])
    # file row c = xdot - R (g edot + h fdot)/rho: S = A K^-1 A^T = 1/M + (4/(M R^2)) R^2 = 5/M
    assert bs.alpha_names == ("c:no_slip", "tau*phi:no_slip")
    assert sp.simplify(bs.A - sp.Matrix([[0, 5 / M], [-5 / M, 0]])) == sp.zeros(2, 2)
    rec = pairs["pseudo_rigid_disc"][0].extra["record"]
    assert rec["A"] == [["0", "5/M"], ["-5/M", "0"]]
    json.dumps(rec)


@pytest.mark.parametrize("name,triple", [("pseudo_rigid_disc", ("x", "dot(e)", "dot(g)")),
                                         ("rolling_disk", ("x", "dot(theta)", "dot(phi)")),
                                         ("knife_edge", ("x", "dot(x)", "dot(phi)"))])
def test_jacobi_defect_nonzero_for_nonholonomic(name, triple, models):
    d = jacobi_defect(models[name], *triple, 4, seed=5, **DRAW.get(name, {}))
    assert np.abs(d).max() > 1e-3


@pytest.mark.parametrize("triple", [("theta2", "dot(x1)", "dot(theta2)"), ("x1", "theta2", "dot(theta2)"),
                                    ("dot(x1)", "dot(theta2)", "theta2")])
def test_jacobi_defect_zero_for_unconstrained_cart_pendulum(triple, models):
    # K depends on theta2, so [u, u] is not zero: this checks the velocity block of the tensor
    d = jacobi_defect(models["cart_pendulum"], *triple, 4, seed=5)
    assert np.abs(d).max() < 1e-12


def test_brackets_accept_strings_and_refuse_bad_ones(models):
    model = models["pseudo_rigid_disc"]
    assert sp.simplify(poisson_bracket(model, "x", "dot(x)") - poisson_bracket(model, x, xd)) == 0
    # the eliminated y is replaced by R*sqrt(g**2 + h**2)
    assert sp.simplify(poisson_bracket(model, "y", "dot(g)")
                       - poisson_bracket(model, "R*sqrt(g**2 + h**2)", "dot(g)")) == 0
    with pytest.raises(ExprError):
        poisson_bracket(model, "x +* 1", "dot(x)")
    with pytest.raises(ExprError):
        nonholonomic_bracket(model, "__import__('os')", "x")


def test_bracket_registered_and_derived(models):
    assert FORMULATIONS["bracket"] is calculate_bracket
    d = derive(models["knife_edge"], ["bracket"])
    assert d.status["bracket"] == "ok"
    assert d.equations["bracket"].mass_matrix == sp.eye(3)


PENDULUM = pathlib.Path(__file__).parent.parent / "systems" / "cartesian_pendulum.yaml"


def _write(tmp_path, body):
    p = tmp_path / "sys.yaml"
    p.write_text(textwrap.dedent(body))
    return load_system(p)


def test_bracket_not_applicable_for_affine_constraint(tmp_path):
    model = _write(tmp_path, """
        name: driven
        parameters: {m: 1, v: 2}
        coordinates: [x, y]
        kinetic: m/2*(dot(x)**2 + dot(y)**2)
        constraints:
          nonholonomic:
            - name: pushed
              expr: dot(x) - v
        """)
    d = derive(model, ["bracket"])
    assert d.status["bracket"].startswith("not_applicable: affine")
    assert "pushed" in d.status["bracket"]


def test_bracket_not_applicable_for_dependent_constraints(tmp_path):
    # rows dependent at the system's own values are refused when it is loaded (test_model_safety);
    # at other values (a study's parameters) they reach the bracket, which says so
    model = _write(tmp_path, """
        name: twice
        parameters: {k: 1}
        coordinates: [x, y]
        kinetic: (dot(x)**2 + dot(y)**2)/2
        constraints:
          nonholonomic:
            - {name: one, expr: dot(x) - dot(y)}
            - {name: two, expr: k*dot(x) - 2*dot(y)}
        """).with_parameters({"k": 2})
    d = derive(model, ["bracket"])
    assert "dependent" in d.status["bracket"] and "one" in d.status["bracket"]


def test_kept_holonomic_constraint_uses_its_differentiated_row(tmp_path):
    """A pendulum in Cartesian coordinates with the rod kept (not eliminated) and a damper on x.

    At rest at angle th (x = l sin th, y = -l cos th) theta'' = -g/l sin th, so
    x'' = l cos th theta'' = -g sin th cos th and y'' = l sin th theta'' = -g sin^2 th."""
    model = load_system(PENDULUM, {"m": 1.3, "L": 0.8, "c": 0.2})
    eb, el = calculate_bracket(model), calculate_lagrange_dalembert(model)
    assert eb.constraint_kinds == ("holonomic",)
    th = 0.7
    l_, g_ = 0.8, 9.81
    rest = [l_ * np.sin(th), -l_ * np.cos(th), 0.0, 0.0]
    fb = _numeric(eb, model.parameter_values)
    yb = _vector_field(fb, eb, 0.0, rest)
    assert np.allclose(yb[2:], [-g_ * np.sin(th) * np.cos(th), -g_ * np.sin(th) ** 2], rtol=0, atol=1e-12)
    fl = _numeric(el, model.parameter_values)
    for s in random_admissible_states(model, 5, seed=4):
        z = [s[v.name] for v in eb.state]
        assert abs(z[0] ** 2 + z[1] ** 2 - l_**2) < 1e-12
        assert np.allclose(_vector_field(fb, eb, 0.0, z), _vector_field(fl, el, 0.0, z), rtol=1e-12, atol=1e-12)


def test_jacobi_defect_zero_for_kept_holonomic_constraint(tmp_path):
    # on the constraint set the bracket is the Poisson bracket of T(rod) (a Dirac bracket)
    model = load_system(PENDULUM, {"m": 1.3, "L": 0.8, "c": 0.2})
    for triple in (("x", "dot(x)", "dot(y)"), ("x", "y", "dot(y)"), ("dot(x)", "dot(y)", "y")):
        assert np.abs(jacobi_defect(model, *triple, 4, seed=6)).max() < 1e-12
