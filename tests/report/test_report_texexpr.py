"""Expressions of the input language typeset as LaTeX (report code has no sympy)."""
from __future__ import annotations

import pytest

from nhstudy.report.mathml import latex_to_mathml
from nhstudy.report.texexpr import TexError, expr_to_latex, name_to_latex, number_to_latex


@pytest.mark.parametrize("text,latex", [
    ("m/2*(dot(x)**2 + dot(y)**2) + J/2*dot(phi)**2",
     r"\frac{m}{2} \left(\dot{x}^{2} + \dot{y}^{2}\right) + \frac{J}{2} \dot{\phi}^{2}"),
    ("dot(x)*sin(phi) - dot(y)*cos(phi)", r"\dot{x} \sin \phi - \dot{y} \cos \phi"),
    ("sin(phi)*x", r"\sin\left(\phi\right) x"),              # not sin(φ x)
    ("a - (b - c)", r"a - \left(b - c\right)"),
    ("a + -b*c", "a - b c"),
    ("-x/2", r"-\frac{x}{2}"),
    ("2*x*3", r"2 x \cdot 3"),
    ("(-x)**2", r"\left(-x\right)^{2}"),
    ("sin(2*t)**2", r"\sin^{2}\left(2 t\right)"),
    ("I2 + m2*b**2", r"I_{2} + m_{2} b^{2}"),
    ("ddot(theta2)", r"\ddot{\theta}_{2}"),
    ("exp(-t/tau)", r"e^{-\frac{t}{\tau}}"),
    ("sqrt(g**2 + h**2)", r"\sqrt{g^{2} + h^{2}}"),
    ("atan2(y, x)", r"\operatorname{atan2}\left(y, x\right)"),
    ("[[0, 0], [0, -a**2*m]]", r"\begin{bmatrix}0 & 0 \\ 0 & -a^{2} m\end{bmatrix}"),
    (1.5e-10, r"1.5 \cdot 10^{-10}"),
])
def test_expression_to_latex(text, latex):
    assert expr_to_latex(text) == latex


@pytest.mark.parametrize("bad", ["m/2*dot(x)**2 +", "x @ y", "foo(x)", "[[1, 2], [3]]",
                                 "__import__('os')", "lambda: 1", "x if y else z", True, None])
def test_what_is_not_an_expression_is_refused(bad):
    with pytest.raises(TexError):
        expr_to_latex(bad)


def test_names_greek_indices_and_words():
    assert name_to_latex("rho8") == r"\rho_{8}"
    assert name_to_latex("m_cart") == r"m_{\mathrm{cart}}"
    assert name_to_latex("Omega") == r"\Omega"
    assert name_to_latex("mass") == r"\mathit{mass}"
    assert name_to_latex("dot(phi)") == r"\dot{\phi}"
    with pytest.raises(TexError):
        name_to_latex("dot(x")


def test_numbers():
    assert number_to_latex(1e-12) == "10^{-12}"
    assert number_to_latex(0.25) == "0.25"
    assert number_to_latex(3.0) == "3"
    assert number_to_latex(float("inf")) == r"\infty"


def test_function_names_get_thin_spaces_and_matrices_own_brackets():
    m = str(latex_to_mathml(r"a \sin \theta + \begin{bmatrix}1\\2\end{bmatrix}"))
    assert '<mspace width="0.1667em"/><mi>sin</mi><mspace width="0.1667em"/>' in m
    assert '<mo stretchy="true" symmetric="false" fence="true" form="prefix">[</mo><mtable>' in m
    assert m.startswith('<math alttext="')


def test_a_long_display_formula_is_broken_into_lines_before_plus_and_minus():
    from nhstudy.report.mathml import split_top_level
    assert split_top_level(r"H = a + \frac{b + c}{2} - \left(x + y\right) + \begin{bmatrix}a + b\end{bmatrix}") == [
        "H = a", r"+ \frac{b + c}{2}", r"- \left(x + y\right)", r"+ \begin{bmatrix}a + b\end{bmatrix}"]
    assert split_top_level(r"\dot{p} = - \frac{a}{b} - x") == [r"\dot{p} = - \frac{a}{b}", "- x"]
    long = "E = " + " + ".join(rf"\frac{{M R^{{2}} \dot{{q}}_{{{i}}}^{{2}}}}{{8}}" for i in range(30))
    html = str(latex_to_mathml(long, True))
    assert html.startswith('<div class="multline">') and html.count("<math") >= 3
    assert str(latex_to_mathml(long, False)).count("<math") == 1          # inline: never broken
