"""The inertia terms of rigid bodies and particles from their velocities (Kane's generalized inertia
forces with the speeds u = dot(q)), instead of differentiating T twice.

For an element with velocity v (components in a frame F turning at w_F) and angular velocity w
(components in a frame G turning at w_G, where its inertia I is constant):

    M   += m (dv/du)^T (dv/du) + (dw/du)^T I (dw/du)
    f   -= m (dv/du)^T (dv/dq u + dv/dt + w_F x v) + (dw/du)^T (I (dw/dq u + dw/dt) + w_G x I w)

which is d/dt dT/du - dT/dq = M u' - f exactly (Kane & Levinson, Dynamics: Theory and Applications,
ch. 4; for u = dot(q) these are Lagrange's equations). Computed in symengine; nothing is expanded.
"""
from __future__ import annotations

import sympy as sp

from ..input.expr import TIME
from .common import Calculus

__all__ = ["inertia_terms"]


def _cross(se, a, b):
    return se.Matrix([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def inertia_terms(elements, q, u):
    """(M, f) as sympy matrices: the mass matrix and the velocity-dependent inertia forces of the
    elements (MassElement, already written in the coordinates q), so that their part of
    Lagrange's equations reads M u' = f."""
    n = len(q)
    if not elements:
        return sp.zeros(n, n), sp.zeros(n, 1)
    symbols = set(q) | set(u) | {TIME}
    for el in elements:
        for part in (el.velocity, el.velocity_rate, el.angular_velocity or (), el.rotation_rate or ()):
            for e in part:
                symbols |= sp.sympify(e).free_symbols
        symbols |= sp.sympify(el.mass).free_symbols
        for row in el.inertia or ():
            for e in row:
                symbols |= sp.sympify(e).free_symbols
    calc = Calculus(symbols)
    se = calc.se
    if se is None:   # pragma: no cover - symengine is a dependency
        raise RuntimeError("symengine is needed for the body-form derivation")
    Q = se.Matrix([calc.to(x) for x in q])
    U = se.Matrix([calc.to(x) for x in u])
    t = calc.to(TIME)
    M = se.zeros(n, n)
    f = se.zeros(n, 1)

    def rate(vec):
        """d/dt of components at fixed u' (the part of the acceleration that is not dv/du u')."""
        return vec.jacobian(Q) * U + vec.diff(t)

    for el in elements:
        m = calc.to(el.mass)
        v = se.Matrix([calc.to(e) for e in el.velocity])
        wF = se.Matrix([calc.to(e) for e in el.velocity_rate])
        Jv = v.jacobian(U)
        a0 = rate(v) + _cross(se, wF, v)
        M += (Jv.T * Jv).mul_scalar(m)        # scalar * Matrix in symengine nests the matrix
        f -= (Jv.T * a0).mul_scalar(m)
        if el.inertia is not None:
            w = se.Matrix([calc.to(e) for e in el.angular_velocity])
            wG = se.Matrix([calc.to(e) for e in el.rotation_rate])
            Im = se.Matrix(3, 3, [calc.to(el.inertia[i][j]) for i in range(3) for j in range(3)])
            Jw = w.jacobian(U)
            M += Jw.T * Im * Jw
            f -= Jw.T * (Im * rate(w) + _cross(se, wG, Im * w))
    Ms = sp.Matrix([[calc.back(M[i, j]) for j in range(n)] for i in range(n)])
    fs = sp.Matrix([calc.back(f[i, 0]) for i in range(n)])
    return Ms, fs
