"""The expression language: allow-list parsing, user names are never sympy built-ins, round trips."""
import sympy as sp
import pytest
from hypothesis import given, settings, strategies as st

from nhstudy.input.expr import ExprError, parse, sym, to_text, vel


def test_user_names_are_plain_real_symbols():
    e = parse("I + E + S + N + Q + O + beta + gamma + zeta")
    names = {s.name for s in e.free_symbols}
    assert names == {"I", "E", "S", "N", "Q", "O", "beta", "gamma", "zeta"}
    assert all(s.is_real for s in e.free_symbols)
    # not the imaginary unit, Euler's number or sympy's gamma function
    assert not e.has(sp.I) and not e.has(sp.E)
    assert parse("I**2") == sym("I") ** 2


def test_dot_time_and_pi():
    e = parse("m*dot(x)**2/2 + sin(pi*t)")
    assert e == sym("m") * vel("x") ** 2 / 2 + sp.sin(sp.pi * sym("t"))


def test_functions_map_to_sympy():
    assert parse("atan2(y, x)") == sp.atan2(sym("y"), sym("x"))
    assert parse("Abs(x) + sign(x) + sqrt(x)") == sp.Abs(sym("x")) + sp.sign(sym("x")) + sp.sqrt(sym("x"))


def test_decimal_numbers_are_exact():
    assert parse("0.1") == sp.Rational(1, 10)
    assert parse("1.0e-10") == sp.Rational(1, 10**10)


@pytest.mark.parametrize("text", [
    "m*dot(x)**2/2 + J/2*dot(phi)**2",
    "-m*g*sin(alpha)*x",
    "x - R*dot(theta)*cos(phi) + exp(1) + atan2(y, x)",
    "mu*M/2*(e**2 + 1/(e*h - f*g)**2 - 3)",
])
def test_round_trip(text):
    e = parse(text)
    assert parse(to_text(e)) == e


@pytest.mark.parametrize("text, message", [
    ("__import__('os').system('true')", "not allowed"),
    ("x.real", "not allowed"),
    ("(lambda: 1)()", "reserved word"),
    ("lambda", "reserved word"),
    ("9**9**9", "larger than the limit"),
    ("((9**64)**64)**64", "bits"),
    ("2**100", "larger than the limit"),
    ("x // y", "'//'"),
    ("x % y", "'%'"),
    ("foo(x)", "unknown function 'foo'"),
    ("dot(x + y)", "exactly one coordinate"),
    ("sin(x, y)", "takes 1 argument"),
    ("sin", "is a function"),
    ("[x]", "not allowed"),
    ("x if y else z", "reserved word"),
    ("1/0", "division by zero"),
    ("", "empty expression"),
    ("x +", "syntax error"),
    ("1j", "complex"),
    ("x" * 20001, "longer than the limit"),
    ("__class__", "may not start with '__'"),
])
def test_refused(text, message):
    with pytest.raises(ExprError) as exc:
        parse(text)
    assert message in str(exc.value)


def test_dot_refused_in_position_only_context():
    with pytest.raises(ExprError, match="positions only"):
        parse("dot(x)", allow_dot=False)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(st.text(max_size=60))
def test_random_text_never_crashes(text):
    try:
        result = parse(text)
    except ExprError:
        return
    assert isinstance(result, sp.Basic)


_atoms = st.sampled_from(["x", "y", "m", "2", "0.5", "dot(x)", "pi", "t", "(x+1)"])


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.recursive(_atoms, lambda inner: st.one_of(
    st.tuples(inner, st.sampled_from(["+", "-", "*", "/", "**"]), inner).map(lambda p: f"({p[0]}){p[1]}({p[2]})"),
    st.tuples(st.sampled_from(["sin", "cos", "exp", "sqrt", "atan"]), inner).map(lambda p: f"{p[0]}({p[1]})"),
), max_leaves=8))
def test_random_expressions_round_trip(text):
    try:
        e = parse(text)
    except ExprError:
        return
    assert parse(to_text(e)) == e
