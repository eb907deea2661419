"""Derivations against the seeds' published equations and against each other."""
import json

import numpy as np
import pytest
import sympy as sp
from click.testing import CliRunner

from nhstudy.cli.commands import main
from nhstudy.derive import calculate_accelerations, calculate_multipliers, derive, frobenius, skew_defect
from nhstudy.input.expr import parse, sym, vel
from nhstudy.input.model import load_system

from conftest import SYSTEMS

S = sym


@pytest.fixture(scope="module")
def derivations():
    return {p.stem: derive(load_system(p)) for p in sorted(SYSTEMS.glob("*.yaml"))
            if p.stem in ("cart_pendulum", "rolling_disk", "knife_edge", "pseudo_rigid_disc")}


def test_cart_pendulum_manipulator_form_is_39_to_41(derivations):
    man = derivations["cart_pendulum"].equations["manipulator"]
    m1, m2, b, I2, g, th = S("m1"), S("m2"), S("b"), S("I2"), S("g"), S("theta2")
    M = sp.Matrix([[m1 + m2, m2 * b * sp.cos(th)], [m2 * b * sp.cos(th), I2 + m2 * b ** 2]])   # (39)
    C = sp.Matrix([[0, -m2 * b * vel("theta2") * sp.sin(th)], [0, 0]])                         # (40)
    G = sp.Matrix([0, m2 * g * b * sp.sin(th)])                                                 # (41)
    assert [s.name for s in man.q] == ["x1", "theta2"]
    assert sp.simplify(man.extra["mass_matrix"] - M) == sp.zeros(2, 2)
    assert sp.simplify(man.extra["coriolis"] - C) == sp.zeros(2, 2)
    assert sp.simplify(man.extra["gravity"] - G) == sp.zeros(2, 1)
    u = man.extra["inputs"].xreplace({S("F_amp"): 0, S("T_amp"): 0})
    assert u == sp.Matrix([S("F"), S("T")])                                                    # (41) u
    assert skew_defect(man) == sp.zeros(2, 2)


def test_cart_pendulum_json_shows_manipulator_block():
    result = CliRunner().invoke(main, ["derive", str(SYSTEMS / "cart_pendulum.yaml"), "--format", "json"])
    assert result.exit_code == 0, result.output
    rec = json.loads(result.output)
    M = [[parse(e) for e in row] for row in rec["manipulator"]["mass_matrix"]]
    assert sp.simplify(M[0][1] - S("b") * S("m2") * sp.cos(S("theta2"))) == 0
    assert rec["eliminated"]["x2"] and set(rec["eliminated"]) == {"y1", "theta1", "x2", "y2"}
    for key in ("coordinates", "eliminated", "parameters", "energy", "constraints", "mass_matrix", "forcing",
                "constraint_matrix", "multipliers", "accelerations", "manipulator", "hamiltonian"):
        assert key in rec


def test_rolling_disk_accelerations_are_33(derivations):
    eq = derivations["rolling_disk"].primary
    acc = dict(zip([q.name for q in eq.q], calculate_accelerations(eq)))
    assert sp.simplify(acc["theta"]) == 0 and sp.simplify(acc["phi"]) == 0          # (33), any m, I, J, R
    # x'' = R(theta'' cos(phi) - theta' phi' sin(phi)), differentiated (17), with theta'' = 0
    R, ph = S("R"), S("phi")
    assert sp.simplify(acc["x"] + R * vel("theta") * vel("phi") * sp.sin(ph)) == 0
    lam = calculate_multipliers(eq)
    assert sp.simplify(lam[0] - S("m") * acc["x"]) == 0                              # (25) x'' = lambda1 (m = 1)


def test_knife_edge_accelerations_are_96_on_the_distribution(derivations):
    eq = derivations["knife_edge"].primary
    acc = dict(zip([q.name for q in eq.q], calculate_accelerations(eq)))
    ph = S("phi")
    on_d = {vel("y"): vel("x") * sp.tan(ph), S("alpha"): 0}
    assert sp.simplify(acc["phi"]) == 0
    assert sp.simplify(acc["x"].xreplace(on_d) + vel("phi") * vel("x") * sp.tan(ph)) == 0   # (96)


def test_disc_energy_after_elimination_is_388(derivations):
    eq = derivations["pseudo_rigid_disc"].primary
    M, R, G, mu = S("M"), S("R"), S("G"), S("mu")
    e, f, g, h, x = (S(c) for c in "efghx")
    de, df, dg, dh, dx = (vel(c) for c in "efghx")
    E388 = (M / 2 * (dx ** 2 + R ** 2 * (g * dg + h * dh) ** 2 / (g ** 2 + h ** 2))
            + M * R ** 2 / 8 * (de ** 2 + df ** 2 + dg ** 2 + dh ** 2)
            + M * G * R * sp.sqrt(g ** 2 + h ** 2)
            + mu * M / 2 * (e ** 2 + f ** 2 + g ** 2 + h ** 2 + 1 / (e * h - f * g) ** 2 - 3))
    assert sp.simplify(eq.energy - E388) == 0
    assert [q.name for q in eq.q] == ["x", "e", "f", "g", "h"]


def _admissible_states(eq, rng, count=5):
    """Random (q, u) with u in the null space of A(q), parameters at their defaults."""
    values = {S(k): v for k, v in eq.parameter_values.items()}
    A = sp.lambdify(eq.q, eq.constraint_matrix.xreplace(values), "numpy")
    out = []
    for _ in range(count):
        q = rng.uniform(0.6, 1.2, eq.n) * rng.choice([-1, 1], eq.n)
        if eq.m:
            Aq = np.atleast_2d(np.array(A(*q), dtype=float))
            _, _, vt = np.linalg.svd(Aq)
            basis = vt[eq.m:].T
            u = basis @ rng.normal(size=basis.shape[1])
        else:
            u = rng.normal(size=eq.n)
        out.append((q, u))
    return out, values


@pytest.mark.parametrize("system", ["cart_pendulum", "rolling_disk", "knife_edge", "pseudo_rigid_disc"])
def test_lagrange_and_hamiltonian_agree_at_admissible_states(derivations, system):
    der = derivations[system]
    lag, ham = der.equations["lagrange_dalembert"], der.equations["hamiltonian"]
    rng = np.random.default_rng(7)
    states, values = _admissible_states(lag, rng)
    t = sym("t")
    args = (t,) + lag.q + lag.u

    def numeric(eq):
        acc = calculate_accelerations(eq).xreplace(values)
        return sp.lambdify(args, list(acc) + list(eq.qdot.xreplace(values)), "numpy")

    fl, fh = numeric(lag), numeric(ham)
    for q, u in states:
        a = np.array(fl(0.3, *q, *u), dtype=float)
        b = np.array(fh(0.3, *q, *u), dtype=float)
        assert np.allclose(a, b, rtol=1e-9, atol=1e-9)
        assert np.allclose(b[lag.n:], u, rtol=1e-12, atol=1e-12)       # Hamilton: q' = dH/dp = u


def test_frobenius_calls_seed_constraints_nonholonomic(derivations):
    for name in ("rolling_disk", "knife_edge", "pseudo_rigid_disc"):
        cons = derivations[name].constraints
        nh = {k: v for k, v in cons.items() if v.get("kind") in ("nonholonomic", "integrable")}
        assert nh and all(not v["integrable"] for v in nh.values()), name


def test_frobenius_finds_an_integrable_velocity_constraint(tmp_path):
    p = tmp_path / "integrable.yaml"
    p.write_text("name: integrable\ncoordinates: [x, y, z]\nkinetic: (dot(x)**2 + dot(y)**2 + dot(z)**2)/2\n"
                 "constraints:\n  nonholonomic:\n    - name: c\n      expr: dot(x) - 2*dot(y)\n"
                 "    - name: d\n      expr: dot(z) - y*dot(x)\n")
    cons = derive(load_system(p)).constraints
    assert cons["c"]["integrable"] is True and cons["c"]["kind"] == "integrable"
    assert cons["d"]["integrable"] is False       # dz - y dx: d(omega) = -dy^dx, omega^d(omega) != 0
    x, y, z = S("x"), S("y"), S("z")
    assert frobenius(sp.Matrix([[1, -2, 0]]), (x, y, z)).integrable
    assert not frobenius(sp.Matrix([[-y, 0, 1]]), (x, y, z)).integrable


def test_default_formulations_skip_what_adds_little_and_say_why(derivations):
    status = derivations["cart_pendulum"].status
    assert status["bracket"].startswith("skipped: the system has no nonholonomic constraints")
    assert derive(load_system(SYSTEMS / "cart_pendulum.yaml"), ["bracket"]).status["bracket"] == "ok"
    assert derivations["rolling_disk"].status["bracket"].startswith("numeric: ")
    assert "the default set evaluates it at states" in derivations["rolling_disk"].status["bracket"]
    assert derive(load_system(SYSTEMS / "rolling_disk.yaml"), ["bracket"]).status["bracket"] == "ok"


def test_coupled_block_size_decides_the_symbolic_inverse():
    from nhstudy.derive.hamiltonian import coupled_block_size
    a, b = S("a"), S("b")
    assert coupled_block_size(sp.diag(a, b, a)) == 1
    assert coupled_block_size(sp.Matrix([[a, 0, b, 0], [0, a, 0, 0], [b, 0, a, b], [0, 0, b, a]])) == 3
    dense = sp.Matrix(4, 4, lambda i, j: a if i == j else b)
    assert coupled_block_size(dense) == 4
