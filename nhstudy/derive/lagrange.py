"""Lagrange–d'Alembert equations with multipliers: M(q) q'' = f(q, q', t) + A(q)^T lambda."""
from __future__ import annotations

import sympy as sp

from ..expr import TIME
from .budget import working_on
from .common import Calculus, _affordable, reduce_model, tidy
from .equations import Equations
from .kane import inertia_terms

__all__ = ["calculate_lagrange_dalembert", "equations_from_reduced"]


def equations_from_reduced(red, formulation: str, mass_matrix, forcing, qdot=None, extra=None) -> Equations:
    n = len(red.q)
    return Equations(
        formulation=formulation, system=red.system, q=red.q, u=red.u, t=TIME,
        parameters=red.parameters, parameter_values=dict(red.parameter_values),
        eliminated=dict(red.eliminated),
        qdot=sp.Matrix(red.u) if qdot is None else sp.Matrix(qdot),
        mass_matrix=mass_matrix, forcing=forcing,
        constraint_names=red.names, constraint_kinds=red.kinds,
        constraint_matrix=red.A, constraint_affine=red.b, constraint_bias=red.bias(),
        holonomic=dict(red.holonomic), energy=tidy(red.T + red.V), forces=red.Q if n else sp.zeros(0, 1),
        extra=dict(extra or {}))


def calculate_lagrange_dalembert(model) -> Equations:
    """d/dt dL/du - dL/dq = Q + A^T lambda, written as M u' = f + A^T lambda. The mass elements of a
    body-form system contribute their inertia terms from their velocities (nhstudy.derive.kane);
    the rest of L (all of it for a hand-written system) is differentiated."""
    red = reduce_model(model)
    q, u, t = red.q, red.u, TIME
    L = red.L_written
    calc = Calculus(L.free_symbols | set(q) | set(u) | {t})
    Ls = calc.to(L)
    with working_on("differentiating the Lagrangian for the mass matrix"):
        p = [calc.diff(Ls, ui) for ui in u]
        M = sp.Matrix([[tidy(calc.back(calc.diff(pi, uj))) for uj in u] for pi in p])
    f = []
    expand = calc.expand if _affordable(L, len(q) + 1) else (lambda e: e)
    for i, qi in enumerate(q):
        with working_on(f"forming and multiplying out the forcing term of {qi.name} (d/dt dL/du - dL/dq)"):
            fi = calc.diff(Ls, qi) - sum((calc.diff(p[i], qj) * calc.to(uj) for qj, uj in zip(q, u)),
                                         calc.to(0)) - calc.diff(p[i], t)
            f.append(tidy(calc.back(expand(fi)) + red.Q[i]))
    f = sp.Matrix(f)
    if red.elements:
        with working_on("the inertia terms of the bodies"):
            Mb, fb = inertia_terms(red.elements, q, u)
            M = (M + Mb).applyfunc(tidy)
            f = (f + fb).applyfunc(tidy)
    return equations_from_reduced(red, "lagrange_dalembert", M, f)
