"""The numeric system a solver integrates: the compiled right-hand side augmented with the work
W of the non-conservative forces (W' = Q . u, integrated as accurately as the motion itself),
constraint stabilization, the projection onto the constraint manifold, and the domain monitor.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..numeric import SingularSystemError

__all__ = ["SimSystem", "project_state", "random_admissible_states", "domain_functions", "holonomic_rows",
           "energy_balance_terms"]


def holonomic_rows(problem):
    """Indices of the rows of A that are differentiated kept holonomic constraints."""
    kinds = problem.equations.constraint_kinds
    return [i for i, k in enumerate(kinds) if k == "holonomic"]


def _min_norm_correction(Minv, C, r):
    """-M^-1 C^T (C M^-1 C^T)^-1 r: the smallest correction in the kinetic-energy metric."""
    S = C @ Minv @ C.T
    try:
        y = np.linalg.solve(S, r)
    except np.linalg.LinAlgError:
        y = np.linalg.lstsq(S, r, rcond=None)[0]
    return -Minv @ C.T @ y


def project_state(problem, t, x, tol=1e-14, maxiter=30):
    """q back onto the kept holonomic manifold phi(q, t) = 0 (Gauss-Newton, minimum norm in the
    kinetic-energy metric), then u onto the constraint distribution A u + b = 0 (the M-orthogonal
    projection). Returns the new state; raises SingularSystemError if M is singular."""
    n = problem.n
    x = np.array(x, dtype=float)
    if problem.m == 0:
        return x
    rows = holonomic_rows(problem)
    M = problem.mass_matrix(t, x)
    try:
        Minv = np.linalg.inv(M)
    except np.linalg.LinAlgError:
        raise SingularSystemError("mass matrix", problem.state_names, t, x, "while projecting") from None
    if rows:
        for _ in range(maxiter):
            phi = problem.position_residuals(t, x)
            if np.max(np.abs(phi)) <= tol:
                break
            C = problem.constraint_matrix(t, x)[rows]
            x[:n] += _min_norm_correction(Minv, C, phi)
        M = problem.mass_matrix(t, x)
        Minv = np.linalg.inv(M)
    A = problem.constraint_matrix(t, x)
    g = problem.velocity_residuals(t, x)
    x[n:] += _min_norm_correction(Minv, A, g)
    return x


def random_admissible_states(problem, count, seed, around=None, spread=0.1, t=0.0, random_time=False,
                             max_condition=None):
    """``count`` random states (t, x) on the constraints at which the equations can be solved: the
    one sampler of the formulation agreement and of the numeric claim checks (the model-level
    sampler of derive.bracket draws states before any equations exist).

    q: near ``around`` (a state: q + spread * N(0, 1) * max(1, |q|), u ~ N(0, 1) times the size of
    its velocities), or uniform in [0.4, 1.4] (away from the zeros where coordinates are often
    singular) with u uniform in [-1, 1]; t fixed, or uniform in [0, 1] with ``random_time``. Then
    projected (:func:`project_state`: q onto the kept holonomic constraints, u onto A u + b = 0).
    Kept where the state and rhs are finite and, with ``max_condition``, the saddle-point matrix is
    that well conditioned and |rhs| < 1e4 (so that roundoff cannot pass for a difference)."""
    rng = np.random.default_rng(seed)
    n = problem.n
    out, tries = [], 0
    while len(out) < count and tries < 50 * count:
        tries += 1
        tt = float(rng.uniform(0.0, 1.0)) if random_time else float(t)
        if around is not None:
            x = np.array(around, dtype=float)
            x[:n] += spread * rng.standard_normal(n) * np.maximum(1.0, np.abs(x[:n]))
            x[n:] = rng.standard_normal(n) * max(1.0, float(np.max(np.abs(x[n:]), initial=0.0)))
        else:
            x = np.concatenate((rng.uniform(0.4, 1.4, n), rng.uniform(-1.0, 1.0, n)))
        try:
            with np.errstate(all="ignore"):
                x = project_state(problem, tt, x)
                y = problem.rhs(tt, x)
                ok = bool(np.all(np.isfinite(x)) and np.all(np.isfinite(y)))
                if ok and max_condition is not None:
                    K = problem.mass_matrix(tt, x)
                    if problem.m:
                        A = problem.constraint_matrix(tt, x)
                        K = np.block([[K, A.T], [A, np.zeros((problem.m, problem.m))]])
                    ok = np.linalg.cond(K) < max_condition and np.max(np.abs(y)) < 1e4
        except (SingularSystemError, ArithmeticError, ValueError, np.linalg.LinAlgError):
            continue
        if ok:
            out.append((tt, x))
    return out


def domain_functions(equations):
    """Expressions that must stay away from zero (denominators) or positive (roots) for the
    equations to make sense, found in the energy and the mass matrix: e.g. det B = e*h - f*g for the
    pseudo-rigid disc, sqrt(g**2 + h**2) for its contact point. Returns [(expr, kind)], kind is
    'nonzero' or 'positive'."""
    out = []
    seen = set()
    exprs = [equations.energy] + list(equations.mass_matrix)
    for e in exprs:
        for p in sp.sympify(e).atoms(sp.Pow):
            base, ex = p.base, p.exp
            if not ex.is_number or base.is_number:
                continue
            kind = None
            if ex.is_negative:
                kind = "nonzero"
            if ex.is_Rational and not ex.is_integer:
                kind = "positive"
            if kind and (base, kind) not in seen and len(seen) < 12:
                seen.add((base, kind))
                out.append((base, kind))
    return out


def energy_balance_terms(equations):
    """What W must contain so that h(t) - h(0) - W(t) = 0 on every motion, h the energy function
    u.dL/du - L of the equations (T + V for a natural system).

    Along motions of M u' = f + A^T lambda, A u + b = 0 (Lagrange–d'Alembert),
        dh/dt = Q.u - dL/dt|explicit - lambda.b,
    so W integrates the power of the forces, the explicit time dependence of the Lagrangian and the
    work of the affine constraint forces. Returns (extra, affine, reason): ``extra`` the expression
    -dL/dt|explicit or None, ``affine`` whether -lambda.b is needed; ``reason`` is None (kept for
    callers: every system has this balance)."""
    eq = equations
    affine = any(sp.sympify(b) != 0 for b in eq.constraint_affine)
    rate = sp.sympify(getattr(eq, "energy_rate", 0))
    return (None if rate == 0 else rate), affine, None


class SimSystem:
    """x = (q, u); the integrated state is y = (q, u, W)."""

    def __init__(self, problem, stabilize="none", baumgarte=(5.0, 25.0), domain=True):
        self.problem = problem
        self.n, self.m = problem.n, problem.m
        self.stabilize = stabilize
        self.alpha, self.beta = baumgarte
        self.rows = holonomic_rows(problem)
        self.nfev = 0
        self.njev = 0
        self.qdot_is_u = problem.equations.qdot == sp.Matrix(problem.equations.u)
        self.has_forces = any(e != 0 for e in problem.equations.forces)
        extra, self._affine, _ = energy_balance_terms(problem.equations)
        self._extra = problem.evaluate(extra) if extra is not None else None
        self.has_work = self.has_forces or self._extra is not None or self._affine
        # the power is all of dW/dt and comes out of the rhs's own core call (rhs_and_power)
        self._power_with_rhs = (self.has_forces and self._extra is None and not self._affine
                                and stabilize != "baumgarte")
        self._domain = domain_functions(problem.equations) if domain else []
        self._domain_f = problem.evaluate([e for e, _ in self._domain]) if self._domain else None

    # -- right-hand side -----------------------------------------------------------------------
    def rhs(self, t, x):
        self.nfev += 1
        if self.stabilize == "baumgarte" and self.m:
            return self._baumgarte(t, x)
        return self.problem.rhs(t, x)

    def power(self, t, x):
        """dW/dt: the power of the forces, plus the explicit time dependence of T and V and the work
        of affine constraint forces where the system has them (see energy_balance_terms)."""
        if not self.has_work:
            return 0.0
        out = self.problem.power(t, x) if self.has_forces else 0.0
        if self._extra is not None:
            out += self._extra(t, x)
        if self._affine:
            out -= float(np.dot(self.problem.multipliers(t, x), self.problem.constraint_affine(t, x)))
        return out

    def F(self, t, y):
        x = y[:-1]
        out = np.empty_like(y)
        if self._power_with_rhs:
            self.nfev += 1
            out[:-1], out[-1] = self.problem.rhs_and_power(t, x)     # one pair of native calls
            return out
        out[:-1] = self.rhs(t, x)
        out[-1] = self.power(t, x)
        return out

    def jac(self, t, y):
        self.njev += 1
        N = len(y)
        J = np.zeros((N, N))
        J[:-1, :-1] = self.problem.jacobian(t, y[:-1])
        return J

    def _baumgarte(self, t, x):
        p, n = self.problem, self.n
        M, A = p.mass_matrix(t, x), p.constraint_matrix(t, x)
        f, c = p.forcing(t, x), p.constraint_bias(t, x)
        g = p.velocity_residuals(t, x)
        target = -c - 2.0 * self.alpha * g
        if self.rows:
            target[self.rows] -= self.beta * p.position_residuals(t, x)
        K = np.block([[M, A.T], [A, np.zeros((self.m, self.m))]])
        try:
            z = np.linalg.solve(K, np.concatenate((f, target)))
        except np.linalg.LinAlgError:
            raise SingularSystemError("saddle-point matrix [[M, A^T], [A, 0]]", p.state_names, t, x,
                                      "exactly singular") from None
        qdot = x[n:] if self.qdot_is_u else p.rhs(t, x)[:n]
        return np.concatenate((qdot, z[:n]))

    # -- geometry ------------------------------------------------------------------------------
    def project(self, t, y):
        out = y.copy()
        out[:-1] = project_state(self.problem, t, y[:-1])
        return out

    def domain_violation(self, t, x, step=False):
        """None, or a message naming the expression that left its domain. With ``step`` (the state
        after each accepted step of one motion, in order) it also finds a denominator that changed
        sign since the previous step: a step that went through a pole (a fixed step jumps over the
        point where it is 0)."""
        if self._domain_f is None:
            return None
        vals = np.atleast_1d(np.asarray(self._domain_f(t, x), dtype=float))
        previous = getattr(self, "_domain_last", None) if step else None
        if step:
            self._domain_last = (float(t), vals)
        return self._domain_message(t, vals, previous)

    def domain_violation_steps(self, T, X):
        """:meth:`domain_violation` with ``step`` over consecutive accepted steps (rows of X at
        times T) in one evaluation: (i, message) of the first step it stops at, or None; the
        previous step is then the row it stopped at (or the last)."""
        if self._domain_f is None:
            return None
        V = np.asarray(self._domain_f(T, X), dtype=float).reshape(len(T), -1)
        nonzero = np.array([k == "nonzero" for _, k in self._domain])
        last = getattr(self, "_domain_last", None)
        before = np.vstack((last[1] if last is not None else np.full(V.shape[1], np.nan), V[:-1]))
        t_before = np.concatenate(([last[0] if last is not None else np.nan], T[:-1]))
        with np.errstate(invalid="ignore"):          # a screen: every row domain_violation stops at, maybe more
            flagged = (~np.isfinite(V) | (nonzero & (np.abs(V) < 1e-8)) | (~nonzero & (V <= 0))
                       | (nonzero & (t_before < T)[:, None] & (V * before < 0))).any(axis=1)
        for i in np.flatnonzero(flagged):
            why = self._domain_message(T[i], V[i], (t_before[i], before[i]) if i or last is not None else None)
            if why:
                self._domain_last = (float(T[i]), V[i])
                return int(i), why
        self._domain_last = (float(T[-1]), V[-1])
        return None

    def _domain_message(self, t, vals, previous):
        from ..input.expr import to_text
        for i, ((e, kind), v) in enumerate(zip(self._domain, vals)):
            if not np.isfinite(v):
                return f"left the domain of the equations: {to_text(e)} is not finite"
            if kind == "nonzero" and abs(v) < 1e-8:
                return f"left the domain of the equations: {to_text(e)} = {v:.3g} -> 0 (a denominator)"
            if kind == "nonzero" and previous is not None and previous[0] < t and v * previous[1][i] < 0:
                return (f"stepped through a pole of the equations: the denominator {to_text(e)} went from "
                        f"{previous[1][i]:.3g} at t = {previous[0]:.6g} to {v:.3g} (it is 0 in between)")
            if kind == "positive" and v <= 0:
                return f"left the domain of the equations: {to_text(e)} = {v:.3g} <= 0 (under a root)"
        return None
