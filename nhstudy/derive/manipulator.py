"""Manipulator form M(q) q'' + C(q, q') q' + g(q) = u, when no multipliers remain (seed 000 (38)–(41))."""
from __future__ import annotations

import sympy as sp

from ..input.expr import TIME
from .common import reduce_model, tidy
from .equations import NotApplicable
from .lagrange import equations_from_reduced

__all__ = ["calculate_manipulator", "ManipulatorNotApplicable", "skew_defect"]


class ManipulatorNotApplicable(NotApplicable):
    pass


def calculate_manipulator(model):
    red = reduce_model(model)
    if red.names:
        raise ManipulatorNotApplicable(
            f"the manipulator form needs every constraint eliminated; {', '.join(red.names)} remain(s) "
            f"with multipliers")
    q, u, t = red.q, red.u, TIME
    n = len(q)
    M = sp.Matrix([[tidy(sp.diff(red.T, ui, uj)) for uj in u] for ui in u])
    at_rest = {ui: 0 for ui in u}
    if M.has(t) or red.T.xreplace(at_rest) != 0 or any(tidy(sp.diff(red.T, ui).xreplace(at_rest)) != 0 for ui in u):
        raise ManipulatorNotApplicable("the kinetic energy is not a quadratic form in the velocities "
                                       "with time-independent coefficients")
    # Christoffel symbols of the first kind: C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) u_k
    C = sp.zeros(n, n)
    for i in range(n):
        for j in range(n):
            C[i, j] = tidy(sum(sp.Rational(1, 2) * (sp.diff(M[i, j], q[k]) + sp.diff(M[i, k], q[j])
                                                  - sp.diff(M[j, k], q[i])) * u[k] for k in range(n)))
    g = sp.Matrix([tidy(sp.diff(red.V, qi)) for qi in q])
    inputs = red.Q
    forcing = (-C * sp.Matrix(u) - g + inputs).applyfunc(tidy)
    extra = {"mass_matrix": M, "coriolis": C, "gravity": g, "inputs": inputs}
    return equations_from_reduced(red, "manipulator", M, forcing, extra=extra)


def skew_defect(eq) -> sp.Matrix:
    """dM/dt - 2C, simplified; plus its transpose — zero when dM/dt - 2C is skew-symmetric."""
    M, C = eq.extra["mass_matrix"], eq.extra["coriolis"]
    Mdot = sp.zeros(*M.shape)
    for qi, ui in zip(eq.q, eq.u):
        Mdot += sp.diff(M, qi) * ui
    N = Mdot - 2 * C
    return (N + N.T).applyfunc(sp.simplify)
