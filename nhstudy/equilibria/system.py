"""The numeric pieces an equilibrium search needs, compiled once from the shared ``Equations``.

State x = (q, u) on TQ' (the coordinates left after holonomic elimination). The vector field is

    X(x) = (u, a(x)),   [M  -A^T] [a]   [  f  ]
                        [A    0 ] [l] = [-bias]

so X keeps A u + b constant (it is tangent to the constraint distribution D). Its exact Jacobian
comes from differentiating that linear system: K d[a, l]/dx_j = d[f, -bias]/dx_j - dK/dx_j [a, l],
with every symbolic derivative (of M, A, f, bias) compiled, not differenced.

A symmetry generator xi(q) is lifted to TQ' as xi^TQ(q, u) = (xi(q), Dxi(q) u); the co-moving
field of a relative equilibrium with group velocities omega is Y = X - sum_a omega_a xi_a^TQ.

Parameters are numbers here, except one optional ``free_parameter`` (a parameter family), which
stays an argument so that the family needs one compilation, and d/dp of everything is exact.
"""
from __future__ import annotations

import time

import numpy as np
import sympy as sp

from ..input.expr import sym, to_text
from ..derive.common import Calculus
from ..numeric.backend import compile_vector

__all__ = ["ComovingSystem", "lift_generators", "PointTimeout"]


class PointTimeout(Exception):
    """An equilibrium point (or a sweep point) went past its time limit."""


def lift_generators(model, eqs, names):
    """Generators named ``names`` written on the free coordinates: a list of (name, xi) with xi an
    n x 1 sympy Matrix of the coordinates q (eliminated coordinates substituted)."""
    subs = {sym(k): v for k, v in eqs.eliminated.items()}
    by_name = {s.name: s for s in model.symmetries}
    out = []
    for name in names:
        gen = by_name[name].generator
        xi = sp.Matrix([sp.sympify(gen.get(str(qi), 0)).xreplace(subs) for qi in eqs.q])
        # on an eliminated coordinate c = c(q) the generator must be the chain rule of the others
        for c, expr in eqs.eliminated.items():
            induced = sum(sp.diff(expr, qi) * xi_i for qi, xi_i in zip(eqs.q, xi))
            declared = sp.sympify(gen.get(c, 0)).xreplace(subs)
            if sp.simplify(induced - declared) != 0:
                raise ValueError(f"symmetry '{name}' is not tangent to the eliminated constraint {c} = "
                                 f"{to_text(expr)}: it moves {c} by {to_text(sp.simplify(induced))} but declares "
                                 f"{to_text(declared)}")
        out.append((name, xi))
    return out


class ComovingSystem:
    """Compiled X, DX, constraints, lifted generators and a family function, at x = (q, u)."""

    def __init__(self, eqs, parameter_values: dict, generators=(), family_expr=None,
                 free_parameter: str | None = None, backend: str | None = None, runtime=()):
        if eqs.qdot != sp.Matrix(eqs.u):
            raise ValueError(f"the {eqs.formulation} equations are not in q' = u form; equilibria use the "
                             f"lagrange_dalembert equations")
        t = eqs.t
        self.eqs = eqs
        self.n, self.m = eqs.n, eqs.m
        self.q, self.u = tuple(eqs.q), tuple(eqs.u)
        self.state_names = tuple(s.name for s in self.q + self.u)
        self.generator_names = tuple(name for name, _ in generators)
        self.free_parameter = free_parameter
        # runtime parameters stay inputs of the compiled function (not differentiated): one
        # compilation serves every value of them (a sweep's grid); set them with set_runtime
        self.runtime_names = tuple(r for r in runtime if r != free_parameter)
        self.runtime_values = np.array([float(parameter_values[r]) for r in self.runtime_names], float)
        numbers = {sym(k): sp.Float(v) for k, v in parameter_values.items()
                   if k != free_parameter and k not in self.runtime_names}
        x = list(self.q) + list(self.u)
        args = x + ([sym(free_parameter)] if free_parameter else [])
        self.nargs = len(args)
        pieces = [eqs.mass_matrix, eqs.constraint_matrix, eqs.forcing, eqs.constraint_bias,
                  eqs.constraint_affine]
        depends_on_t = [p for p in pieces if any(sp.sympify(e).has(t) for e in p)]
        if depends_on_t or any(sp.sympify(h).has(t) for h in eqs.holonomic.values()):
            raise ValueError("the equations depend explicitly on time t: equilibria need an autonomous system")
        # numbers substituted and every derivative taken in symengine (sympy's diff of a bicycle's
        # mass matrix by 17 arguments took minutes); Calculus falls back to sympy without it
        calc = Calculus(set(args) | set(numbers) | {t})
        subs = {calc.to(k): calc.to(v) for k, v in numbers.items()}
        subs[calc.to(t)] = calc.to(0)
        xs = [calc.to(a) for a in args]

        def num(e):
            return calc.to(e).xreplace(subs) if subs else calc.to(e)

        M = [num(e) for e in eqs.mass_matrix]
        A = [num(e) for e in eqs.constraint_matrix]
        f = [num(e) for e in eqs.forcing]
        bias = [num(e) for e in eqs.constraint_bias]
        b = [num(e) for e in eqs.constraint_affine]
        phi = [num(e) for e in eqs.holonomic.values()]
        qs, us = xs[:self.n], xs[self.n:2 * self.n]
        lifts = []
        for _, xi in generators:
            xi = [num(e) for e in xi]
            Dxi_u = [sum((c.diff(qj) * uj for qj, uj in zip(qs, us)), calc.to(0)) for c in xi]
            lifts.extend(xi + Dxi_u)
        self.k = len(generators)
        fam = [num(family_expr)] if family_expr is not None else []
        # value blocks, then their Jacobians with respect to all arguments (rows of len(args))
        blocks = [("M", M), ("A", A), ("f", f), ("bias", bias), ("b", b), ("phi", phi), ("xi", lifts),
                  ("s", fam)]
        exprs, self._slices = [], {}
        for name, block in blocks:
            self._slices[name] = (len(exprs), len(block))
            exprs.extend(block)
        for name, block in blocks:
            jac = [e.diff(a) for e in block for a in xs]
            self._slices["d" + name] = (len(exprs), len(jac))
            exprs.extend(jac)
        self._f = compile_vector(args + [sym(r) for r in self.runtime_names], exprs, backend)
        self.deadline = None          # a time.monotonic() past which evaluate raises PointTimeout

    # -- evaluation -------------------------------------------------------------------------------
    def set_runtime(self, values: dict):
        """New values of the runtime parameters (by name); the others keep theirs."""
        for i, name in enumerate(self.runtime_names):
            if name in values:
                self.runtime_values[i] = float(values[name])

    def evaluate(self, x, p=None) -> "Point":
        """Everything at one state (and free-parameter value)."""
        if self.deadline is not None and time.monotonic() > self.deadline:
            raise PointTimeout("the point took longer than its time limit")
        args = np.concatenate([np.asarray(x, float), [] if p is None else [float(p)]])
        if self.free_parameter and p is None:
            raise ValueError(f"a value of the family parameter {self.free_parameter} is needed")
        return Point(self, args, self._f(np.concatenate([args, self.runtime_values])))

    def block(self, values, name, shape=None):
        start, size = self._slices[name]
        out = values[start:start + size]
        return out.reshape(shape) if shape is not None else out


class Point:
    """The compiled blocks at one argument vector, with X, DX, the lifted generators and C = d(A u + b)/dx."""

    def __init__(self, system: ComovingSystem, args, values):
        s, n, m, k, N = system, system.n, system.m, system.k, system.nargs
        self.system, self.args = s, args
        u = args[n:2 * n]
        M = s.block(values, "M", (n, n))
        A = s.block(values, "A", (m, n))
        f = s.block(values, "f")
        bias = s.block(values, "bias")
        b = s.block(values, "b")
        K = np.zeros((n + m, n + m))
        K[:n, :n], K[:n, n:], K[n:, :n] = M, -A.T, A
        self.condition = float(np.linalg.cond(K))
        sol = np.linalg.solve(K, np.concatenate([f, -bias]))
        a, lam = sol[:n], sol[n:]
        dM = s.block(values, "dM", (n, n, N))
        dA = s.block(values, "dA", (m, n, N))
        df = s.block(values, "df", (n, N))
        dbias = s.block(values, "dbias", (m, N))
        rhs = np.concatenate([df - np.einsum("ijk,j->ik", dM, a) + np.einsum("jik,j->ik", dA, lam),
                              -dbias - np.einsum("ijk,j->ik", dA, a)])
        dsol = np.linalg.solve(K, rhs)
        self.multipliers = lam
        self.X = np.concatenate([u, a])
        DX = np.zeros((2 * n, N))
        DX[:n, n:2 * n] = np.eye(n)
        DX[n:, :] = dsol[:n]
        self.DX = DX                                  # 2n x N (last column: d/dp, if any)
        self.constraint = A @ u + b                   # m
        dC = np.einsum("ijk,j->ik", dA, u) + s.block(values, "db", (m, N))
        dC[:, n:2 * n] += A
        self.C = dC                                   # d(A u + b)/d(args), m x N
        hcount = s.block(values, "phi").size
        self.phi = s.block(values, "phi")
        self.dphi = s.block(values, "dphi", (hcount, N))
        self.xi = s.block(values, "xi", (k, 2 * n)).T                 # 2n x k
        self.dxi = s.block(values, "dxi", (k, 2 * n, N))              # k x 2n x N
        fam = s.block(values, "s")
        self.s = float(fam[0]) if fam.size else None
        self.ds = s.block(values, "ds", (1, N))[0] if fam.size else None

    def comoving(self, omega):
        """Y = X - sum omega_a xi_a^TQ and its Jacobian DY (2n x N) at fixed omega."""
        omega = np.asarray(omega, float)
        Y = self.X - self.xi @ omega if omega.size else self.X.copy()
        DY = self.DX - np.einsum("a,aij->ij", omega, self.dxi) if omega.size else self.DX.copy()
        return Y, DY
