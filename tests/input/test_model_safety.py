"""Systems whose equations are not determined, and hostile values in system files (issues 20, 27).

The saddle-point matrix [[M, A^T], [A, 0]] is regular exactly when the constraint rows A are
independent and M is positive definite on ker A. Refused (exit 2, located) when that fails at every
state: dependent rows, rows that contradict each other, a mass matrix singular on the motions the
constraints allow. Accepted when it fails only on a subset (a coordinate singularity), with closed
forms that are numbers; a study that starts on the subset is refused at its initial state.
Also: eliminations whose closed form goes through complex numbers, surrogates in strings, inertias
of 1e308. Every outcome below is the one the issue states, or a hand derivation written out here.
"""
from __future__ import annotations

import textwrap
from dataclasses import replace

import numpy as np
import pytest
import sympy as sp

from fuzz_support import invoke
from nhstudy.derive import calculate_multipliers, derive
from nhstudy.derive.closed_form import SingularClosedForm
from nhstudy.derive.record import derivation_record
from nhstudy.core.errors import InputError
from nhstudy.input.expr import parse
from nhstudy.input.model import load_system
from nhstudy.numeric import compile as compile_problem

SINGULAR_ON_SUBSET = """
    name: singular_on_subset
    coordinates: [x, e]
    kinetic: dot(x)**2/2
    constraints:
      nonholonomic:
        - {name: c, expr: dot(x) - e*dot(e)}
    """


def _file(tmp_path, text, name="sys.yaml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text), encoding="utf-8")
    return p


def _refusal(path):
    with pytest.raises(InputError) as exc:
        load_system(path)
    return exc.value.problems


def _study(tmp_path, system, initial, name="study.yaml"):
    return _file(tmp_path, f"""
        title: study
        system: {system.name}
        formulations: [lagrange_dalembert]
        simulations:
          - name: s
            initial: {initial}
            t_end: 1
            samples: 10
        report: {{formats: [json]}}
        """, name)


def _same(text, expected):
    return sp.simplify(parse(text) - parse(expected)) == 0


# -- 1. singular saddle-point matrices ------------------------------------------------------------

def test_singular_only_on_a_subset_is_accepted_with_its_closed_forms(tmp_path):
    # T = x'^2/2 with x' = e e': x'' = lambda, 0 = -e lambda, so lambda = 0 and x'' = 0; the
    # constraint differentiated, x'' = e'^2 + e e'', gives e'' = -e'^2/e (singular on e = 0)
    path = _file(tmp_path, SINGULAR_ON_SUBSET)
    rec = derivation_record(derive(load_system(path), ["lagrange_dalembert"]))
    assert _same(rec["multipliers"]["c"], "0")
    assert _same(rec["accelerations"]["x"], "0")
    assert _same(rec["accelerations"]["e"], "-dot(e)**2/e")
    result = invoke("derive", path)
    assert result.exit_code == 0 and "nan" not in result.output


def test_singular_only_on_a_subset_simulates_and_refuses_a_start_on_the_subset(tmp_path):
    path = _file(tmp_path, SINGULAR_ON_SUBSET)
    problem = compile_problem(derive(load_system(path), ["lagrange_dalembert"]).primary)
    # at x = 0, e = 2, x' = e e' = 2, e' = 1: rates (x', e', x'', e'') = (2, 1, 0, -1/2)
    assert np.allclose(problem.rhs(0.0, np.array([0.0, 2.0, 2.0, 1.0])), [2.0, 1.0, 0.0, -0.5], atol=1e-12)
    on = _study(tmp_path, path, "{x: 0, e: 0, dot(e): 1}")
    result = invoke("validate", on)
    assert result.exit_code == 2
    assert "simulations[0].initial" in result.output and "no inertia along dot(e)" in result.output
    off = _study(tmp_path, path, "{x: 0, e: 1, dot(e): 1}", "off.yaml")
    assert invoke("validate", off).exit_code == 0


def test_dependent_rows_that_depend_on_the_position_are_refused_where_they_are(tmp_path):
    path = _file(tmp_path, """
        name: twice
        coordinates: [x, y]
        kinetic: (dot(x)**2 + dot(y)**2)/2
        constraints:
          nonholonomic:
            - {name: c1, expr: dot(x) - y*dot(y)}
            - {name: c2, expr: 2*dot(x) - 2*y*dot(y)}
        """)
    (p,) = _refusal(path)
    assert (p.path, p.line) == ("constraints.nonholonomic[1]", 8)
    assert "the constraint rows are dependent at every sampled state (rank 1 of 2: c1, c2)" in p.message
    for command in ("validate", "derive"):
        result = invoke(command, path)
        assert result.exit_code == 2 and "nan" not in result.output


def test_contradicting_rows_are_refused_for_the_system_and_a_study_on_it(tmp_path):
    path = _file(tmp_path, """
        name: contradict
        coordinates: [x, y]
        kinetic: (dot(x)**2 + dot(y)**2)/2
        constraints:
          nonholonomic:
            - {name: c1, expr: dot(x) - 1}
            - {name: c2, expr: dot(x) - 2}
        """)
    (p,) = _refusal(path)
    assert p.path == "constraints.nonholonomic[1]"
    assert "the constraints c1, c2 contradict each other everywhere" in p.message
    study = _study(tmp_path, path, "{x: 0, y: 0}")
    for args in (("validate", study), ("run", "--format", "json", "--quiet", "--out", tmp_path / "out", study)):
        result = invoke(*args)
        assert result.exit_code == 2 and "contradict each other" in result.output
    assert not (tmp_path / "out").exists()


def test_only_the_rows_involved_are_named(tmp_path):
    path = _file(tmp_path, """
        name: three
        coordinates: [x, y, z]
        kinetic: (dot(x)**2 + dot(y)**2 + dot(z)**2)/2
        constraints:
          nonholonomic:
            - {name: a, expr: dot(x) - dot(y)}
            - {name: free, expr: dot(z) - x*dot(y)}
            - {name: b, expr: 3*dot(x) - 3*dot(y)}
        """)
    (p,) = _refusal(path)
    assert p.path == "constraints.nonholonomic[2]"
    assert "(rank 2 of 3: a, b)" in p.message


def test_rows_dependent_only_on_a_subset_are_accepted(tmp_path):
    # dot(x) -+ y dot(y): independent wherever y != 0
    path = _file(tmp_path, """
        name: subset
        coordinates: [x, y, z]
        kinetic: (dot(x)**2 + dot(y)**2 + dot(z)**2)/2
        constraints:
          nonholonomic:
            - {name: c1, expr: dot(x) - y*dot(y)}
            - {name: c2, expr: dot(x) + y*dot(y)}
        """)
    assert [c.name for c in load_system(path).nonholonomic] == ["c1", "c2"]


def test_kept_holonomic_rows_that_repeat_each_other_are_refused(tmp_path):
    path = _file(tmp_path, """
        name: rod_twice
        coordinates: [x, y]
        kinetic: (dot(x)**2 + dot(y)**2)/2
        constraints:
          holonomic:
            - {name: h1, expr: x - y}
            - {name: h2, expr: 2*x - 2*y}
        """)
    (p,) = _refusal(path)
    assert p.path == "constraints.holonomic[1]" and "(rank 1 of 2: h1, h2)" in p.message


FIVE = """
    name: five
    coordinates: [x, y, z, w, e]
    kinetic: (dot(x) + dot(y))**2/2 + dot(z)**2/2 + dot(w)**2/2 + dot(e)**2/2 + dot(z)*dot(w)/4
    """


def test_a_mass_matrix_singular_everywhere_is_refused_with_its_direction(tmp_path):
    path = _file(tmp_path, FIVE)
    (p,) = _refusal(path)
    assert (p.path, p.line) == ("kinetic", 4)
    assert "the mass matrix is singular everywhere (no inertia along dot(x) - dot(y))" in p.message
    result = invoke("derive", path)
    assert result.exit_code == 2 and "internal error" not in result.output


def test_a_singular_mass_matrix_that_the_constraint_completes_gets_the_saddle_point_solution(tmp_path):
    # five coordinates, M singular along dot(x) - dot(y), which the constraint determines: the
    # closed forms (through M + A^T A) agree with a numeric solve of [[M, A^T], [A, 0]]
    path = _file(tmp_path, FIVE.replace("name: five", "name: five_tied") + """
    potential: x**2/2 + y**2
    constraints:
      nonholonomic:
        - {name: c, expr: dot(x) - dot(y) - z*dot(w)}
    """)
    der = derive(load_system(path), ["lagrange_dalembert"])
    rec = derivation_record(der)
    eq = der.primary
    state = {"x": 0.3, "y": -0.2, "z": 0.7, "w": 0.1, "e": 0.4,
             "dot(x)": 0.9, "dot(y)": 0.5, "dot(z)": -0.3, "dot(w)": 0.8, "dot(e)": 0.2}
    subs = {s: state[s.name] for s in (*eq.q, *eq.u)}
    M = np.array(eq.mass_matrix.xreplace(subs), dtype=float)
    A = np.array(eq.constraint_matrix.xreplace(subs), dtype=float)
    f = np.array(eq.forcing.xreplace(subs), dtype=float).ravel()
    c = np.array(eq.constraint_bias.xreplace(subs), dtype=float).ravel()
    assert abs(np.linalg.det(M)) < 1e-12
    K = np.block([[M, A.T], [A, np.zeros((1, 1))]])
    z = np.linalg.solve(K, np.concatenate([f, -c]))          # z = [u'; -lambda]: M u' = f + A^T lambda
    acc, lam = z[:5], -z[5:]
    closed = [float(parse(rec["accelerations"][n]).xreplace({parse(k): v for k, v in state.items()}))
              for n in ("x", "y", "z", "w", "e")]
    assert np.allclose(closed, acc, atol=1e-12)
    assert np.isclose(float(parse(rec["multipliers"]["c"]).xreplace({parse(k): v for k, v in state.items()})),
                      lam[0], atol=1e-12)


def test_a_velocity_without_inertia_that_a_constraint_fixes_compiles_and_validates(tmp_path):
    # T = x'^2/2, V = x^2/2, y' = x': lambda = 0, x'' = -x, y'' = -x (LLVM refused the unrolled
    # solve's division by the zero pivot: exit 3)
    path = _file(tmp_path, """
        name: tied
        coordinates: [x, y]
        kinetic: dot(x)**2/2
        potential: x**2/2
        constraints:
          nonholonomic:
            - {name: c, expr: dot(y) - dot(x)}
        """)
    problem = compile_problem(derive(load_system(path), ["lagrange_dalembert"]).primary)
    assert np.allclose(problem.rhs(0.0, np.array([0.5, 0.0, 0.2, 0.2])), [0.2, 0.2, -0.5, -0.5], atol=1e-12)
    assert invoke("validate", _study(tmp_path, path, "{x: 1, y: 0, dot(x): 0}")).exit_code == 0


def test_units_of_very_different_sizes_are_not_a_singular_mass_matrix(tmp_path):
    for value in ("1.0e+300", "1.0e-300"):
        path = _file(tmp_path, f"""
            name: scales
            parameters: {{A: {value}}}
            coordinates: [x, y]
            kinetic: A*dot(x)**2/2 + dot(y)**2/2
            """)
        assert load_system(path).parameter_values == {"A": float(value)}


def test_closed_forms_of_rows_dependent_identically_are_refused_not_nan(tmp_path):
    # the rows of such a system are refused when it is loaded; equations that reach the closed
    # forms anyway (rows made dependent by hand here) raise instead of giving nan
    path = _file(tmp_path, """
        name: pair
        coordinates: [x, y]
        kinetic: (dot(x)**2 + dot(y)**2)/2
        constraints:
          nonholonomic:
            - {name: one, expr: dot(x) - dot(y)}
            - {name: two, expr: dot(x) + dot(y)}
        """)
    eq = derive(load_system(path), ["lagrange_dalembert"]).primary
    assert [str(v) for v in calculate_multipliers(eq)] == ["0", "0"]
    twice = replace(eq, constraint_matrix=sp.Matrix([[1, -1], [2, -2]]))
    with pytest.raises(SingularClosedForm):
        calculate_multipliers(twice)


# -- 2. input errors that were internal errors --------------------------------------------------------

def test_an_elimination_with_complex_roots_keeps_the_real_one(tmp_path):
    path = _file(tmp_path, """
        name: cubic
        coordinates: [x, y]
        kinetic: (dot(x)**2 + dot(y)**2)/2
        constraints:
          holonomic:
            - {name: h, expr: y**3 + y + 1, eliminate: y}
        """)
    y = float(load_system(path).eliminated["y"])
    real_roots = [r.real for r in np.roots([1, 0, 1, 1]) if abs(r.imag) < 1e-12]
    assert real_roots == [pytest.approx(y, abs=1e-12)]
    for command in ("validate", "derive"):
        assert invoke(command, path).exit_code == 0


def test_an_elimination_whose_real_roots_need_complex_numbers_is_refused(tmp_path):
    path = _file(tmp_path, """
        name: casus
        coordinates: [x, y]
        kinetic: (dot(x)**2 + dot(y)**2)/2
        constraints:
          holonomic:
            - {name: h, expr: y**3 - 3*y + 1, eliminate: y}
        """)
    (p,) = _refusal(path)
    assert p.path == "constraints.holonomic[0].eliminate" and p.line == 7
    assert "has 3 real solution(s) for 'y'" in p.message and "through complex numbers" in p.message
    assert invoke("derive", path).exit_code == 2


@pytest.mark.parametrize("escape", ["\\ud800", "\\udfff", "\\ud83d\\ude00"])
def test_a_surrogate_in_a_string_is_refused_with_its_line(tmp_path, escape):
    system = _file(tmp_path, f"""
        name: s
        title: "{escape}"
        coordinates: [x]
        kinetic: dot(x)**2/2
        """)
    (p,) = _refusal(system)
    assert p.line == 3 and "surrogate U+D" in p.message
    result = invoke("derive", system)
    assert result.exit_code == 2 and "internal error" not in result.output
    tiny = _file(tmp_path, "name: tiny\ncoordinates: [x]\nkinetic: dot(x)**2/2\n", "tiny.yaml")
    study = _file(tmp_path, f'title: "{escape}"\nsystem: {tiny.name}\nreport: {{formats: [json, html]}}\n',
                  "st.yaml")
    for args in (("validate", study), ("run", "--format", "html", "--quiet", "--out", tmp_path / "out", study)):
        result = invoke(*args)
        assert result.exit_code == 2 and "st.yaml:1" in result.output and "surrogate" in result.output


def test_a_character_beyond_the_bmp_written_as_itself_or_as_a_long_escape_is_text(tmp_path):
    for text in ('"\\U0001F600"', "😀"):
        path = _file(tmp_path, f"name: s\ntitle: {text}\ncoordinates: [x]\nkinetic: dot(x)**2/2\n")
        assert load_system(path).title == "\U0001F600"


COIN = """
    name: coin
    parameters: {{m: 1, r: 1, g: 9.81, A: {A}}}
    coordinates: [x, y, psi, theta, phi]
    frames:
      A: {{parent: N, rotate: {{axis: z, angle: psi}}}}
      B: {{parent: A, rotate: {{axis: x, angle: theta}}}}
      C: {{parent: B, rotate: {{axis: y, angle: phi}}}}
    points:
      P: {{position: [x, y, 0], frame: N}}
      G: {{from: P, position: [0, 0, r], frame: B}}
    bodies:
      coin: {{frame: C, mass_center: G, mass: m, inertia: {{principal: {principal}, frame: C}}}}
    gravity: {{vector: [0, 0, -g], frame: N}}
    contacts:
      - {{kind: rolling, body: coin, point: P, surface: {{plane: z}}}}
    """


@pytest.mark.parametrize("principal", ["[A, 1, 1]", "[1, A, 1]", "[1, 1, A]"])
def test_a_huge_moment_breaks_the_triangle_inequality_wherever_it_is(tmp_path, principal):
    path = _file(tmp_path, COIN.format(A="1.0e+308", principal=principal))
    (p,) = _refusal(path)
    assert p.path == "bodies.coin.inertia"
    assert "violates the triangle inequality: the principal moments 1, 1, 1e+308" in p.message


def test_an_inertia_beyond_the_floats_is_refused_and_a_huge_valid_one_is_not_an_internal_error(tmp_path):
    (p,) = _refusal(_file(tmp_path, COIN.format(A="1.0e+308", principal="[A*10, 1, 1]")))
    assert p.path == "bodies.coin.inertia" and "is not finite at the parameter values" in p.message
    # a valid inertia (A, A, A) this large: its energy overflows, which is said, not a LinAlgError
    result = invoke("validate", _file(tmp_path, COIN.format(A="1.0e+308", principal="[A, A, A]"), "big.yaml"))
    assert result.exit_code == 2 and "internal error" not in result.output
    assert "infinite at every sampled state" in result.output
    # and at sizes the floats hold, it is accepted (the mass matrix is not judged by its units)
    assert load_system(_file(tmp_path, COIN.format(A="1.0e+200", principal="[A, A, A]"), "ok.yaml"))
