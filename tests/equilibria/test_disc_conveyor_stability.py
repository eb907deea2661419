"""A second opinion on the conveyor-belt stability verdict, from the nonlinear flow itself.

The thesis (§3.13) says the conveyor-belt relative equilibrium is unstable for almost all rho8; the
tool's reduced eigenvalues say spectrally stable. Here the equilibrium is built by hand — the
co-moving condition is checked on the compiled vector field — and a small admissible perturbation is
integrated: an eigenvalue with positive real part would make the invariants (sigma8, sigma10,
sigma17, sigma1, sigma2) drift away exponentially; they stay at the size of the perturbation.
"""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import nhstudy
from nhstudy.numeric import compile as compile_problem


@pytest.fixture(scope="module")
def disc():
    eq = nhstudy.derive(nhstudy.load_system("pseudo_rigid_disc"), ["lagrange_dalembert"]).primary
    return compile_problem(eq)


def conveyor_state(rho, G=1.0, mu=1.0, R=1.0):
    """x, e, f, g, h, then velocities, with f = g = 0 and the body rotating at w2 (hand-derived:
    the flow of x-translation w1 and body rotation w2 with no slip gives w1 = -R e w2)."""
    s1 = (mu + math.sqrt(mu ** 2 - 4 * G * mu * R * rho ** 5)) / (2 * G * R * rho ** 3)
    e, h = math.sqrt(s1), rho
    xd = math.sqrt(4 * mu * (s1 - 1 / (rho ** 2 * s1)))
    w2 = -xd / (R * e)
    return np.array([0, e, 0, 0, h, xd, 0, -w2 * e, w2 * h, 0]), w2


def invariants(X):
    e, f, g, h = X[1:5]
    de, df, dg, dh = X[6:10]
    return np.array([g * g + h * h, g * dg + h * dh, X[5], e * e + f * f, e * g + f * h])


@pytest.mark.parametrize("rho", [0.5, 0.7])
def test_perturbed_conveyor_belt_stays_close(disc, rho):
    x0, w2 = conveyor_state(rho)
    r = disc.rhs(0.0, x0)
    # co-moving: u' equals the lifted body-rotation generator applied to u
    assert np.allclose(r[5:], w2 * np.array([0, x0[7], -x0[6], x0[9], -x0[8]]), atol=1e-12)
    rng = np.random.default_rng(3)
    x1 = x0 + 1e-5 * rng.normal(size=10)
    A = disc.constraint_matrix(0.0, x1)[0]
    x1[5:] -= A * (A @ x1[5:]) / (A @ A)                 # back onto the no-slip distribution
    sol = solve_ivp(disc.rhs, (0, 150), x1, method="DOP853", rtol=1e-11, atol=1e-12, dense_output=True)
    assert sol.status == 0
    early = max(np.abs(invariants(sol.sol(t)) - invariants(x0)).max() for t in np.linspace(0, 15, 300))
    late = max(np.abs(invariants(sol.sol(t)) - invariants(x0)).max() for t in np.linspace(135, 150, 300))
    # an unstable mode with Re(lambda) >= 0.05 would grow the deviation by e^(0.05*135) > 800
    assert late < 3 * early and late < 1e-3
