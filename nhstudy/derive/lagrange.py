"""Lagrange–d'Alembert equations with multipliers: M(q) q'' = f(q, q', t) + A(q)^T lambda."""
from __future__ import annotations

from functools import cache

import sympy as sp

from ..input.expr import TIME
from ..input.budget import working_on
from .common import Calculus, _affordable, reduce_model, tidy
from .equations import Equations
from .kane import inertia_terms

__all__ = ["calculate_lagrange_dalembert", "equations_from_reduced"]


ENERGY_FUNCTION = ("h = T2 - T0 + V, the energy function u.dL/du - L: the kinetic energy has terms linear in "
                   "the velocities or free of them (a moving frame), so T + V is not what the motion conserves")


def energy_function(red):
    """(h, kind, -dL/dt): the energy function u.dL/du - L of the reduced system, which is T + V when T is
    a quadratic form in the velocities, and the explicit time rate -dL/dt|_(q,u) of its balance
    dh/dt = Q.u - dL/dt - lambda.b along motions of Lagrange-d'Alembert."""
    q, u, t = red.q, red.u, TIME
    T, V = red.T, red.V
    calc = Calculus(T.free_symbols | set(q) | set(u) | {t})
    Ts = calc.to(T)
    zero = {calc.to(ui): 0 for ui in u}
    grads = [calc.diff(Ts, ui) for ui in u]
    natural = Ts.xreplace(zero) == 0 and all(g.xreplace(zero) == 0 for g in grads)
    rate = sp.Integer(0)
    if T.has(t) or V.has(t):
        rate = tidy(calc.back(calc.diff(calc.to(V), t) - calc.diff(Ts, t)))
    if natural:
        return tidy(T + V), "T + V", rate
    h = sum((g * calc.to(ui) for g, ui in zip(grads, u)), calc.to(0)) - Ts
    return tidy(calc.back(calc.expand(h)) + V), ENERGY_FUNCTION, rate


def equations_from_reduced(red, formulation: str, mass_matrix, forcing, qdot=None, extra=None) -> Equations:
    n = len(red.q)
    energy, kind, rate = energy_function(red)
    return Equations(
        formulation=formulation, system=red.system, q=red.q, u=red.u, t=TIME,
        parameters=red.parameters, parameter_values=dict(red.parameter_values),
        eliminated=dict(red.eliminated),
        qdot=sp.Matrix(red.u) if qdot is None else sp.Matrix(qdot),
        mass_matrix=mass_matrix, forcing=forcing,
        constraint_names=red.names, constraint_kinds=red.kinds,
        constraint_matrix=red.A, constraint_affine=red.b, constraint_bias=red.bias(),
        holonomic=dict(red.holonomic), energy=energy, forces=red.Q if n else sp.zeros(0, 1),
        extra=dict(extra or {}), energy_kind=kind, energy_rate=rate, charts=dict(red.charts))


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
        entry = cache(lambda e: tidy(calc.back(e)))      # M is symmetric: each pair converted and tidied once
        M = sp.Matrix([[entry(calc.diff(pi, uj)) for uj in u] for pi in p])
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
            M = (M + Mb).applyfunc(cache(tidy))      # symmetric: each pair tidied once
            f = (f + fb).applyfunc(tidy)
    return equations_from_reduced(red, "lagrange_dalembert", M, f)
