"""Hamilton's equations with constraint forces (seed 001 (15), seed 000 (44)–(47)).

Momenta p = dL/du, H(q, p) = p.u - L by the Legendre transform, and
    q' = dH/dp,   p' = -dH/dq + Q + A^T lambda.
In the shared form (p = M u, so p' = M u' + (dM/dt) u):
    M u' = -dH/dq|_{p = M u} - (dM/dt) u + Q + A^T lambda,   q' = dH/dp|_{p = M u}.
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from ..input.expr import sym
from .common import Calculus, reduce_model, tidy, time_derivative
from .equations import NotApplicable
from .lagrange import equations_from_reduced
from .sizes import coupled_blocks

__all__ = ["calculate_hamiltonian", "momentum_symbols", "MAX_SYMBOLIC_INVERSE"]

MAX_SYMBOLIC_INVERSE = 6     # coordinates
MAX_COUPLED_BLOCK = 3        # size of the largest block of M coupled by nonzero off-diagonal entries


def coupled_block_size(M) -> int:
    """The size of the largest set of coordinates that M couples (connected through M[i, j] != 0)."""
    return max((len(b) for b in coupled_blocks(M)), default=0)


def momentum_symbols(q):
    return tuple(sym(f"p_{qi.name}") for qi in q)


def calculate_hamiltonian(model):
    red = reduce_model(model)
    q, u = red.q, red.u
    L = red.L
    n = len(q)
    ps = momentum_symbols(q)
    if n > MAX_SYMBOLIC_INVERSE:
        raise NotApplicable(f"skipped: the symbolic Legendre transform needs M^-1 of the {n}x{n} mass matrix, "
                            f"done only up to n = {MAX_SYMBOLIC_INVERSE} (it grows factorially); the "
                            f"Lagrange-d'Alembert form covers this system")
    # second derivatives in symengine (sympy's diff of a 3-D body's L took minutes), tidied in sympy
    calc = Calculus(L.free_symbols | set(q) | set(u))
    Ls = calc.to(L)
    dL = [calc.diff(Ls, ui) for ui in u]
    Mse = [[calc.diff(dL[i], uj) for uj in u] for i in range(n)]
    if any(calc.diff(Mse[i][j], uk) != 0 for i in range(n) for j in range(n) for uk in u):
        raise NotApplicable("the Lagrangian is not quadratic in the velocities; this Legendre transform "
                            "assumes L = 1/2 u^T M(q) u + p0(q)^T u + L0(q)")
    entry = cache(lambda e: tidy(calc.back(e)))      # symmetric: each pair converted and tidied once
    M = sp.Matrix([[entry(Mse[i][j]) for j in range(n)] for i in range(n)])
    # the part of p linear-free in u (from terms of L linear in u, e.g. moving frames)
    zero = {ui: 0 for ui in u}
    block = coupled_block_size(M)
    if block > MAX_COUPLED_BLOCK:
        raise NotApplicable(f"skipped: the symbolic Legendre transform needs M^-1, and the mass matrix couples "
                            f"{block} coordinates (symbolic inverses are done up to {MAX_COUPLED_BLOCK} coupled "
                            f"coordinates; they grow factorially); the Lagrange-d'Alembert form covers this system")
    p0 = sp.Matrix([tidy(calc.back(dL[i]).xreplace(zero)) for i in range(n)])
    # Legendre transform of L = 1/2 u^T M u + p0^T u + L0(q, t):  H = 1/2 (p - p0)^T M^-1 (p - p0) - L0
    L0 = tidy(L.xreplace(zero))
    # M^-1 = adj(M) / det(M), both division-free (Berkowitz): sympy's default inverse picks pivots
    # with simplify() and took ~6 s on the 5x5 rolling coin
    det = tidy(M.det(method="berkowitz"))
    if det == 0:
        raise NotApplicable("the mass matrix is singular (det M = 0): no Legendre transform")
    Minv = M.adjugate(method="berkowitz").applyfunc(lambda e: tidy(e) / det)
    shifted = sp.Matrix(ps) - p0
    H = tidy(sp.expand((shifted.T * Minv * shifted)[0, 0] / 2)) - L0
    to_u = dict(zip(ps, list(M * sp.Matrix(u) + p0)))
    dH_dp = sp.Matrix([tidy(sp.diff(H, pi).xreplace(to_u)) for pi in ps])
    dH_dq = sp.Matrix([sp.diff(H, qi).xreplace(to_u) for qi in q])
    # (dM/dt) u + d(p0)/dt : the rate of p at fixed u'
    pdot_fixed = [time_derivative((M[i, :] * sp.Matrix(u))[0, 0] + p0[i], q, u) for i in range(n)]
    forcing = sp.Matrix([tidy(-dH_dq[i] - pdot_fixed[i] + red.Q[i]) for i in range(n)])
    back = dict(zip(u, list(Minv * shifted)))
    pdot = [tidy(-sp.diff(H, qi) + red.Q[i].xreplace(back)) for i, qi in enumerate(q)]
    extra = {
        "momenta": {qi.name: tidy(sp.diff(L, ui)) for qi, ui in zip(q, u)},
        "momentum_symbols": ps,
        "H": H,
        "equations": {
            **{f"dot({qi.name})": tidy(sp.diff(H, pi)) for qi, pi in zip(q, ps)},
            **{f"dot({pi.name})": e for pi, e in zip(ps, pdot)},
        },
        "constraint_forces": "+ A(q)^T lambda on each dot(p)" if red.names else None,
    }
    return equations_from_reduced(red, "hamiltonian", M, forcing, qdot=dH_dp, extra=extra)
