"""The benchmark's n-link pendulum on a cart: nhstudy's compiled field against an independent
formulation, sympy.physics.mechanics KanesMethod (no PyDy needed), at random states."""
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import nhstudy

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import nlink  # noqa: E402


def kane_rhs(n):
    kane, q, u, constants = nlink.kane_model(n)
    values = nlink.parameter_values(n)
    subs = {c: values[str(c)] for c in constants}
    M = kane.mass_matrix.xreplace(subs)
    F = kane.forcing.xreplace(subs)
    xs = sp.symbols(f"s0:{2 * (n + 1)}")
    back = dict(zip(list(q) + list(u), xs))
    fM = sp.lambdify([xs], M.xreplace(back), "numpy")
    fF = sp.lambdify([xs], F.xreplace(back), "numpy")

    def rhs(x):
        acc = np.linalg.solve(np.array(fM(x), dtype=float), np.array(fF(x), dtype=float).ravel())
        return np.concatenate((x[n + 1:], acc))
    return rhs


@pytest.mark.parametrize("n", [1, 2])
def test_nlink_rhs_matches_kanes_method(tmp_path, n):
    model = nhstudy.load_system(nlink.write_system(n, tmp_path))
    problem = nhstudy.compile(nhstudy.derive(model, ["lagrange_dalembert"]).primary)
    assert problem.state_names[:n + 1] == ("x",) + tuple(f"th{i}" for i in range(1, n + 1))
    ref = kane_rhs(n)
    rng = np.random.default_rng(n)
    for _ in range(5):
        x = rng.uniform(-1.5, 1.5, 2 * (n + 1))
        a, b = problem.rhs(0.0, x), ref(x)
        assert np.abs(a - b).max() <= 1e-10 * max(1.0, np.abs(b).max())


@pytest.mark.slow
def test_nlink_rhs_matches_kanes_method_n4(tmp_path):
    test_nlink_rhs_matches_kanes_method(tmp_path, 4)


def test_nlink_generator_refuses_n_below_one(tmp_path):
    with pytest.raises(ValueError, match="at least 1"):
        nlink.write_system(0, tmp_path)
