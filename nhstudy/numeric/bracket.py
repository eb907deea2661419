"""The non-holonomic bracket of seed 002 §2.5 evaluated numerically at states: no symbolic inverse.

The symbolic structure (``nhstudy.derive.bracket``) inverts the metric K and the matrix
A K^-1 A^T symbolically; that grows factorially with the coordinates K couples, so the default
set forms it only up to 6 coordinates. Here only derivatives are symbolic (in symengine) and
compiled once:

    K = d2L/du2,  J = d(dL/du)/dq,  dL/dq,  Q,  A,  C = d(A u)/dq

and at each state (q, u) numpy forms, with the same conventions as the symbolic structure:

    Pi = [[0, -K^-1], [K^-1, N K^-1 - (N K^-1)^T]],   N = K^-1 J       (dK/dq_a u + dp0/dq_a = J e_a)
    alpha = (dc_k = [C_k, A_k], tau*phi_k = [A_k, 0]),   A_ij = alpha_i^T Pi alpha_j
    {f1, f2} = a^T Pi b - (Xi^T Pi^T b)^T A^-1 (Xi^T Pi^T a)        (a, b = grad f1, grad f2)
    grad E = [J^T u - dL/dq, K u]                                   (E = u.dL/du - L)
    Y = P_H (Pi^T grad E + [0, K^-1 Q]),  P_H X = X + Pi^T Xi A^-1 Xi^T X

``NumericBracket.rhs(t, x)`` is the bracket's vector field Y, so the formulation comparison treats
it like any compiled formulation; ``nonholonomic``/``poisson``/``pairing`` evaluate brackets of
two functions at states for the claims. Agreement with the symbolic structure where both exist is
tested (tests/numeric/test_bracket_numeric.py)."""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..input.expr import TIME, parse
from ..derive.common import Calculus, bracket_applicability, elimination_subs, parameter_subs, reduce_model
from ..derive.equations import NotApplicable
from .backend import compile_vector

__all__ = ["NumericBracket", "numeric_bracket"]


class NumericBracket:
    """The bracket structure of one system at numeric states (see the module docstring)."""

    formulation = "bracket"

    def __init__(self, model, parameters: dict | None = None, backend: str | None = None):
        red = reduce_model(model)
        why = bracket_applicability(red)
        if why:
            raise NotApplicable(why)
        self.model, self.red = model, red
        self.system = red.system
        q, u = tuple(red.q), tuple(red.u)
        self.q, self.u = q, u
        self.n, self.m = n, m = len(q), red.A.rows
        self.state_names = tuple(s.name for s in q + u)
        self._subs = parameter_subs(model, parameters)
        L = red.L
        calc = Calculus(L.free_symbols | red.A.free_symbols | red.Q.free_symbols | set(q) | set(u) | {TIME})
        Ls = calc.to(L)                     # everything in symengine: sympy's diff and xreplace took 7 s
        U = [calc.to(ui) for ui in u]       # of the bicycle's 9
        p = [calc.diff(Ls, ui) for ui in u]
        K = [calc.diff(pi, uj) for pi in p for uj in u]
        if any(set(k.free_symbols) & set(U) for k in K):
            raise NotApplicable("the kinetic energy is not quadratic in the velocities")
        J = [calc.diff(pi, qa) for pi in p for qa in q]
        dLdq = [calc.diff(Ls, qa) for qa in q]
        A = [[calc.to(red.A[k, j]) for j in range(n)] for k in range(m)]
        c = [sum((Akj * uj for Akj, uj in zip(row, U)), calc.to(0)) for row in A]
        C = [calc.diff(ck, qa) for ck in c for qa in q]
        values = {calc.to(k): calc.to(v) for k, v in self._subs.items()}
        exprs = K + J + dLdq + [calc.to(Qi) for Qi in red.Q] + [e for row in A for e in row] + C
        self._args = (TIME,) + q + u
        self._f = compile_vector(self._args, [e.subs(values) if values else e for e in exprs], backend)
        self._grads = {}

    # -- the blocks at a state ---------------------------------------------------------------------
    def _blocks(self, t, x):
        n, m = self.n, self.m
        x = np.asarray(x, dtype=float)
        v = self._f(np.concatenate(([float(t)], x)))
        sizes = [n * n, n * n, n, n, m * n, m * n]
        parts = np.split(v, np.cumsum(sizes)[:-1])
        K, J = parts[0].reshape(n, n), parts[1].reshape(n, n)
        return K, J, parts[2], parts[3], parts[4].reshape(m, n), parts[5].reshape(m, n)

    def structure(self, t, x):
        """(Pi, Xi, A) at the state x = (q, u): the Poisson tensor, the constraint covectors as
        columns (dc_1..dc_m, tau*phi_1..tau*phi_m) and the matrix A of (2.31)."""
        K, J, _, _, A, C = self._blocks(t, x)
        return self._structure(K, J, A, C)

    def _structure(self, K, J, A, C):
        n, m = self.n, self.m
        Kinv = np.linalg.inv(K)
        NK = Kinv @ J @ Kinv
        Pi = np.zeros((2 * n, 2 * n))
        Pi[:n, n:] = -Kinv
        Pi[n:, :n] = Kinv
        Pi[n:, n:] = NK - NK.T
        Xi = np.zeros((2 * n, 2 * m))
        Xi[:n, :m], Xi[n:, :m], Xi[:n, m:] = C.T, A.T, A.T
        return Pi, Xi, Xi.T @ Pi @ Xi

    def rhs(self, t, x) -> np.ndarray:
        """Y = P_H (X_E + Z_Q): the bracket's (q', u') at x."""
        n = self.n
        x = np.asarray(x, dtype=float)
        K, J, dLdq, Q, A, C = self._blocks(t, x)
        Pi, Xi, Am = self._structure(K, J, A, C)
        u = x[n:]
        gradE = np.concatenate((J.T @ u - dLdq, K @ u))
        X = Pi.T @ gradE
        X[n:] += np.linalg.solve(K, Q)
        if self.m:
            X = X + Pi.T @ Xi @ np.linalg.solve(Am, Xi.T @ X)
        return X

    # -- brackets of functions -----------------------------------------------------------------
    def function(self, f) -> sp.Expr:
        """A function of TQ' (expression or expression-language text), eliminated coordinates replaced."""
        e = parse(f) if isinstance(f, str) else sp.sympify(f)
        subs = elimination_subs(self.red.eliminated, self.q, self.u)
        return e.xreplace(subs) if subs else e

    def _gradient(self, f, t, x) -> np.ndarray:
        e = self.function(f)
        key = sp.srepr(e)
        g = self._grads.get(key)
        if g is None:
            z = self.q + self.u
            extra = e.free_symbols - set(self._args) - set(self._subs)
            if extra:
                raise ValueError(f"{f} has symbols that are neither state, time nor a parameter: "
                                 f"{', '.join(sorted(s.name for s in extra))}")
            g = self._grads[key] = compile_vector(self._args, [sp.diff(e, zi).xreplace(self._subs) for zi in z])
        return g(np.concatenate(([float(t)], np.asarray(x, dtype=float))))

    def poisson(self, f1, f2, t, x) -> float:
        """[f1, f2] at x (the thesis's sign, <df2 | X_f1>)."""
        Pi, _, _ = self.structure(t, x)
        return float(self._gradient(f1, t, x) @ Pi @ self._gradient(f2, t, x))

    def nonholonomic(self, f1, f2, t, x) -> float:
        """{f1, f2} of (2.35) at x."""
        Pi, Xi, Am = self.structure(t, x)
        a, b = self._gradient(f1, t, x), self._gradient(f2, t, x)
        value = a @ Pi @ b
        if self.m:
            left, right = Xi.T @ Pi.T @ a, Xi.T @ Pi.T @ b
            value -= right @ np.linalg.solve(Am, left)
        return float(value)

    def pairing(self, f1, f2, t, x) -> float:
        """<tau*phi(f2) | X_f1> at x, for f2 linear in the velocities (tau*phi(f2) = sum_i df2/du_i dq_i)."""
        n = self.n
        Pi, _, _ = self.structure(t, x)
        b = self._gradient(f2, t, x)
        tau = np.concatenate((b[n:], np.zeros(n)))
        return float(self._gradient(f1, t, x) @ Pi @ tau)


_CACHE: dict = {}


def numeric_bracket(model, parameters: dict | None = None) -> NumericBracket:
    """The numeric bracket of a model at the given parameter values (cached per file content)."""
    values = tuple(sorted({**model.parameter_values, **(parameters or {})}.items()))
    key = (getattr(model, "sha256", None), model.name, values)
    if key[0] is not None and key in _CACHE:
        return _CACHE[key]
    nb = NumericBracket(model, parameters)
    if key[0] is not None:
        if len(_CACHE) >= 8:
            _CACHE.pop(next(iter(_CACHE)))
        _CACHE[key] = nb
    return nb
