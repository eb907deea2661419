"""The cheap simplification and linear-algebra paths that replaced sympy's simplify/inv: each must
give an expression exactly equal to its input (checked numerically at random points) and the
readable form where it is known by hand. No timings here (those are in benchmarks/)."""
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from nhstudy import derive, load_system
from nhstudy.derive.closed_form import _solve
from nhstudy.derive.common import Calculus, tidy
from nhstudy.input.expr import parse, sym

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import nlink  # noqa: E402

S = sym


def numerically_equal(a, b, symbols, rng, k=5):
    f = sp.lambdify(symbols, a - b, "numpy")
    return all(abs(f(*rng.uniform(0.2, 1.3, len(symbols)))) < 1e-12 for _ in range(k))


def test_tidy_collapses_sin2_plus_cos2():
    m2, b, I2, th = S("m2"), S("b"), S("I2"), S("theta2")
    e = m2 * b**2 * sp.sin(th)**2 + m2 * b**2 * sp.cos(th)**2 + I2
    assert tidy(e) == I2 + b**2 * m2


def test_tidy_cancels_a_rational_expression_to_its_hand_value():
    x, y = S("x"), S("y")
    assert tidy((x**2 - y**2) / (x - y)) == x + y
    # and one that needs sin^2 + cos^2 = 1 between numerator and denominator
    th = S("th")
    assert tidy((sp.sin(th)**2 + sp.cos(th)**2) * x / (1 + 0 * x)) == x


@pytest.mark.parametrize("text", [
    "sin(a)**3*cos(a) + sin(a)*cos(a)**3",
    "(e*h - f*g)**-2 + sqrt(g**2 + h**2)*(g*dot(e) + h*dot(f))/(g**2 + h**2)",
    "m/2*(dot(x) + R*cos(phi)*dot(theta))**2 - tan(phi)*dot(phi)",
    "(a + b)**4/(a**2 - b**2)",
])
def test_tidy_returns_an_equal_expression(text):
    e = parse(text)
    syms = sorted(e.free_symbols, key=lambda s: s.name)
    assert numerically_equal(tidy(e), e, syms, np.random.default_rng(0))


def test_tidy_leaves_large_expressions_alone():
    xs = sp.symbols("x0:300", real=True)
    e = sp.Add(*[sp.sin(x) ** 2 * sp.cos(y) for x, y in zip(xs, xs[1:])])   # > 800 nodes
    assert tidy(e) is e


def test_calculus_round_trip_keeps_real_symbols():
    x, dx = S("x"), S("dot(x)")
    L = dx**2 * sp.cos(x) / 2
    calc = Calculus(L.free_symbols)
    d = calc.back(calc.diff(calc.diff(calc.to(L), dx), dx))
    assert d == sp.cos(x) and all(s.is_real for s in d.free_symbols)


@pytest.mark.parametrize("M", [
    sp.diag(S("m"), S("m"), S("J")),
    sp.Matrix([[S("a"), S("b") * sp.cos(S("q"))], [S("b") * sp.cos(S("q")), S("c")]]),
    sp.Matrix(4, 4, lambda i, j: S(f"k{min(i, j)}{max(i, j)}") + (3 if i == j else 0)),
    sp.Matrix(5, 5, lambda i, j: (S(f"k{min(i, j)}{max(i, j)}") + (3 if i == j else 0))),
])
def test_closed_form_solve_matches_a_numeric_solve(M):
    rhs = sp.Matrix([S(f"r{i}") for i in range(M.rows)])
    sol = _solve(M, rhs)
    syms = sorted((M.free_symbols | rhs.free_symbols), key=lambda s: s.name)
    rng = np.random.default_rng(1)
    vals = dict(zip(syms, rng.uniform(0.5, 1.5, len(syms))))
    Mn = np.array(M.xreplace(vals), dtype=float)
    rn = np.array(rhs.xreplace(vals), dtype=float).ravel()
    np.testing.assert_allclose(np.array(sol.xreplace(vals), dtype=float).ravel(), np.linalg.solve(Mn, rn),
                               rtol=1e-10)


def test_linear_elimination_is_solved_directly(tmp_path):
    model = load_system(nlink.write_system(2, tmp_path))
    th1, th2, x = S("th1"), S("th2"), S("x")
    l1, l2 = S("l1"), S("l2")
    assert sp.expand(model.eliminated["X2"] - (x + l1 * sp.sin(th1) + l2 * sp.sin(th2))) == 0
    assert sp.expand(model.eliminated["Y1"] + l1 * sp.cos(th1)) == 0


def test_hamiltonian_is_skipped_above_the_symbolic_inverse_limit(tmp_path):
    model = load_system(nlink.write_system(6, tmp_path))         # 7 coordinates
    d = derive(model, ["lagrange_dalembert", "hamiltonian"])
    assert d.status["lagrange_dalembert"] == "ok"
    assert d.status["hamiltonian"].startswith("not_applicable: skipped: the symbolic Legendre transform")
    assert "7x7" in d.status["hamiltonian"]


def _random_sums(seed, count):
    """Seeded sums of monomials (and products of such sums) in symbols and sin/cos of symbols, with
    integer and rational coefficients of both signs and a common factor in some."""
    import random
    rng = random.Random(seed)
    syms = [S(n) for n in ("a", "b", "x", "th1", "th2", "dot(x)")]
    atoms = syms + [sp.sin(syms[3]), sp.cos(syms[3]), sp.sin(syms[4]), sp.cos(syms[4])]
    coeffs = [1, -1, 2, -2, 3, -4, 6, sp.Rational(1, 2), sp.Rational(-1, 2), sp.Rational(3, 4), sp.Rational(-2, 3)]

    def monomial(k):
        return sp.Mul(*[rng.choice(atoms) ** rng.randint(1, 3) for _ in range(rng.randint(0, k))])
    for _ in range(count):
        common = rng.choice([1, 2, -1, sp.Rational(1, 2), sp.Rational(-3, 2)]) * monomial(2)
        inner = sp.Add(*[rng.choice(coeffs) * monomial(3) for _ in range(rng.randint(2, 5))])
        other = sp.Add(*[rng.choice(coeffs) * monomial(1) for _ in range(rng.randint(1, 3))])
        yield common * inner * other


def test_fast_expand_and_factor_terms_are_sympys_exactly():
    # tidy's own routes for polynomials (symengine's expand converted back; factor_terms on plain dicts)
    # must give sympy's expand and factor_terms node for node: the derivation record depends on them
    from nhstudy.derive.common import _expand, _factor_terms, _monomial_sum, _polynomial
    checked = 0
    for e in _random_sums(0, 150):
        assert _polynomial(e)
        expanded = _expand(e)
        assert sp.srepr(expanded) == sp.srepr(sp.expand(e)), e
        if _monomial_sum(expanded):
            checked += 1
            assert sp.srepr(_factor_terms(expanded)) == sp.srepr(sp.factor_terms(expanded)), expanded
    assert checked > 100
    # outside their class both are sympy's own
    th = S("th1")
    for e in (sp.Float(0.5) * th + th**2, sp.sqrt(th) * (th + 1), sp.exp(th) * (th + 2) - 2 * sp.exp(th)):
        assert not _monomial_sum(sp.expand(e)) or not _polynomial(e)
        assert _expand(e) == sp.expand(e) and _factor_terms(sp.expand(e)) == sp.factor_terms(sp.expand(e))


def test_fast_factor_terms_on_the_nlink_mass_matrix(tmp_path):
    # the entries of an expanded mass matrix: l1*l2*(m2*sin(th1)*sin(th2) + ... ) as sympy writes it
    from nhstudy.derive.common import _factor_terms
    eq = derive(load_system(nlink.write_system(4, tmp_path)), ["lagrange_dalembert"]).primary
    for e in eq.mass_matrix:
        expanded = sp.expand(e)
        assert sp.srepr(_factor_terms(expanded)) == sp.srepr(sp.factor_terms(expanded))
    l1, l2, th1, th2 = S("l1"), S("l2"), S("th1"), S("th2")
    m = [S(f"m{i}") for i in range(5)]
    want = l1 * l2 * sum((mk * (sp.sin(th1) * sp.sin(th2) + sp.cos(th1) * sp.cos(th2)) for mk in m[2:]), 0)
    assert sp.expand(eq.mass_matrix[1, 2] - want) == 0 and eq.mass_matrix[1, 2] == eq.mass_matrix[2, 1]
