"""The compiled numeric problem: fast callables of (t, x), x = (q, u), built from one ``Equations``.

    q' = qdot(q, u, t)
    [[M, A^T], [A, 0]] [u'; -lambda] = [f; -c]       (c = constraint_bias; M u' = f + A^T lambda)

The saddle-point matrix K and the right side r are produced by one compiled function (common
subexpressions shared), then solved with LAPACK. Everything else (energy, residuals, the
Jacobian, user expressions) is compiled on first use. No sympy work happens per call.
"""
from __future__ import annotations

import numpy as np
import sympy as sp
from scipy.linalg.lapack import dgesv, dgetrf, dgetri, dgetrs

from ..derive.common import elimination_subs
from ..expr import parse, sym
from .backend import compile_vector, se, to_symengine
from .errors import SingularSystemError

__all__ = ["NumericProblem"]

# a pivot of U smaller than this times the largest one counts as singular (LU with partial pivoting)
SINGULAR_RTOL = 1e-13


def _flat(matrix):
    return [matrix[i, j] for i in range(matrix.rows) for j in range(matrix.cols)]


class NumericProblem:
    """Numeric callables of one formulation's equations with the parameter values substituted."""

    def __init__(self, equations, parameters: dict, backend: str | None = None):
        eq = equations
        self.equations = eq
        self.formulation = eq.formulation
        self.system = eq.system
        self.parameters = dict(parameters)
        self.n, self.m = eq.n, eq.m
        self.state_names = eq.state_names
        self.coordinate_names = tuple(s.name for s in eq.q)
        self.velocity_names = tuple(s.name for s in eq.u)
        self.constraint_names = tuple(eq.constraint_names)
        self.holonomic_names = tuple(eq.holonomic)
        self._args = (eq.t,) + tuple(eq.q) + tuple(eq.u)
        self._values = {sym(k): sp.Float(v) if not isinstance(v, sp.Basic) else v
                        for k, v in self.parameters.items()}
        self.backend = backend
        n, m = self.n, self.m
        K, r = self._saddle_exprs()
        self._core = self._compile(list(eq.qdot) + _flat(K) + list(r))
        self._lazy = {}
        self._k = n + m
        self._buf = np.empty(1 + 2 * n)          # rhs's input and output buffers (not thread-safe)
        self._out = np.empty(self._core.size)
        self.counters = {"rhs": 0, "jacobian": 0}

    # -- building -------------------------------------------------------------------------------
    def _saddle_exprs(self):
        """K = [[M, A^T], [A, 0]] and r = [f; -c], symbolic."""
        eq, n, m = self.equations, self.n, self.m
        K = sp.zeros(n + m, n + m)
        K[:n, :n] = eq.mass_matrix
        if m:
            K[:n, n:] = eq.constraint_matrix.T
            K[n:, :n] = eq.constraint_matrix
        r = sp.Matrix.vstack(eq.forcing, -eq.constraint_bias) if m else sp.Matrix(eq.forcing)
        return K, r

    def __getstate__(self):
        # the symbolic equations are not pickled with the compiled code (a caller that sends a
        # problem to another process re-attaches its own equations); nhstudy's on-disk cache stores
        # no compiled code at all
        state = dict(self.__dict__)
        state["equations"] = None
        return state

    def attach(self, equations):
        """Re-attach the symbolic equations after unpickling (see ``__getstate__``)."""
        if equations.state_names != self.state_names or equations.formulation != self.formulation:
            raise ValueError(f"these are the equations of {equations.system}/{equations.formulation}, "
                             f"not of {self.system}/{self.formulation}")
        self.equations = equations
        return self

    def _numeric(self, expr, allowed=()):
        """Parameters replaced by their values; refuses any other free symbol."""
        e = sp.sympify(expr).xreplace(self._values)
        extra = e.free_symbols - set(self._args) - set(allowed)
        if extra:
            names = ", ".join(sorted(s.name for s in extra))
            raise ValueError(f"the expression {expr} has symbols that are neither state, time nor a "
                             f"parameter with a value: {names}")
        return e

    def _compile(self, exprs, extra_args=()):
        args = self._args + tuple(extra_args)
        return compile_vector(args, [self._numeric(e, extra_args) for e in exprs], self.backend)

    def _get(self, key, build):
        f = self._lazy.get(key)
        if f is None:
            f = self._lazy[key] = build()
        return f

    def _point(self, t, x):
        x = np.asarray(x, dtype=float)
        if x.shape[-1] != 2 * self.n:
            raise ValueError(f"the state of {self.system} has {2 * self.n} entries "
                             f"({', '.join(self.state_names)}); found {x.shape[-1]}")
        if x.ndim == 1:
            return np.concatenate(([float(t)], x))
        tt = np.broadcast_to(np.asarray(t, dtype=float), x.shape[:1])[:, None]
        return np.concatenate((tt, x), axis=1)

    # -- the saddle-point system ----------------------------------------------------------------
    def _split(self, out):
        n, k = self.n, self.n + self.m
        qdot = out[..., :n]
        K = out[..., n:n + k * k].reshape(out.shape[:-1] + (k, k))
        r = out[..., n + k * k:]
        return qdot, K, r

    def _singular(self, t, x, detail):
        what = "saddle-point matrix [[M, A^T], [A, 0]]" if self.m else "mass matrix"
        return SingularSystemError(what, self.state_names, t, x, detail)

    def _solve(self, K, r, t, x):
        """z with K z = r by LAPACK gesv; a zero pivot, or one below SINGULAR_RTOL times the largest,
        is a SingularSystemError (never garbage)."""
        lu, piv, z, info = dgesv(K, r)
        if info > 0:
            raise self._singular(t, x, "exactly singular")
        d = np.abs(lu.diagonal())
        lo, hi = d.min(), d.max()
        if not lo > SINGULAR_RTOL * hi:      # also catches NaN
            raise self._singular(t, x, f"smallest LU pivot {lo:.3g}, largest {hi:.3g}")
        return z

    def _z(self, t, x):
        out = self._core(self._point(t, x))
        qdot, K, r = self._split(out)
        return qdot, K, self._solve(K, r, t, x)

    def rhs(self, t, x) -> np.ndarray:
        """(q', u') at one state, the multipliers eliminated."""
        self.counters["rhs"] += 1
        buf = self._buf
        buf[0] = t
        try:
            buf[1:] = x
        except ValueError:
            self._point(t, x)            # raises the message that names the state
            raise
        out = self._core.into(buf, self._out)
        n, k = self.n, self._k
        K, r = out[n:n + k * k].reshape(k, k), out[n + k * k:]
        lu, piv, z, info = dgesv(K, r)
        d = [abs(v) for v in lu.diagonal().tolist()]   # plain floats: cheaper than numpy at this size
        if info > 0 or not min(d) > SINGULAR_RTOL * max(d) or sum(d) != sum(d):   # last: NaN
            self._solve(K, r, t, x)        # raises, with the detail
        res = np.empty(2 * n)
        res[:n] = out[:n]
        res[n:] = z[:n]
        return res

    def rhs_many(self, t, X) -> np.ndarray:
        """rhs at many states: X has one state per row; t a scalar or one time per row."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        out = self._core(self._point(t, X))
        qdot, K, r = self._split(out)
        try:
            z = np.linalg.solve(K, r[..., None])[..., 0]
        except np.linalg.LinAlgError:
            for i in range(X.shape[0]):   # find the offending state and say which
                self.rhs(np.broadcast_to(t, X.shape[:1])[i], X[i])
            raise  # pragma: no cover
        if not np.all(np.isfinite(z)):
            bad = int(np.argmin(np.all(np.isfinite(z), axis=1)))
            self.rhs(np.broadcast_to(t, X.shape[:1])[bad], X[bad])
        return np.concatenate((qdot, z[:, :self.n]), axis=1)

    def multipliers(self, t, x) -> np.ndarray:
        """lambda in M u' = f + A^T lambda (the symmetric K solves for -lambda)."""
        qdot, K, z = self._z(t, x)
        return -z[self.n:]

    def accelerations_and_multipliers(self, t, x):
        qdot, K, z = self._z(t, x)
        return z[:self.n].copy(), -z[self.n:]

    # -- matrices and residuals -----------------------------------------------------------------
    def mass_matrix(self, t, x) -> np.ndarray:
        qdot, K, r = self._split(self._core(self._point(t, x)))
        return K[:self.n, :self.n].copy()

    def constraint_matrix(self, t, x) -> np.ndarray:
        qdot, K, r = self._split(self._core(self._point(t, x)))
        return K[self.n:, :self.n].copy()

    def forcing(self, t, x) -> np.ndarray:
        qdot, K, r = self._split(self._core(self._point(t, x)))
        return r[:self.n].copy()

    def constraint_bias(self, t, x) -> np.ndarray:
        qdot, K, r = self._split(self._core(self._point(t, x)))
        return -r[self.n:]

    def constraint_affine(self, t, x) -> np.ndarray:
        f = self._get("affine", lambda: self._compile(list(self.equations.constraint_affine)))
        return f(self._point(t, x))

    def velocity_residuals(self, t, x) -> np.ndarray:
        """A u + b, one entry per constraint row (nonholonomic, then differentiated holonomic)."""
        eq = self.equations
        f = self._get("velres", lambda: self._compile(
            list(eq.constraint_matrix * sp.Matrix(eq.u) + eq.constraint_affine) if self.m else []))
        return f(self._point(t, x))

    def position_residuals(self, t, x) -> np.ndarray:
        """phi(q, t) of each kept holonomic constraint (``holonomic_names`` order)."""
        f = self._get("posres", lambda: self._compile(list(self.equations.holonomic.values())))
        return f(self._point(t, x))

    def energy(self, t, x) -> float:
        f = self._get("energy", lambda: self._compile([self.equations.energy]))
        return float(f(self._point(t, x))[0])

    def power(self, t, x) -> float:
        """Q . u: the power of the non-conservative forces (dE/dt = power on motions without
        explicit time dependence of T and V)."""
        f = self._get("power", lambda: self._compile([self.equations.power()]))
        return float(f(self._point(t, x))[0])

    # -- the Jacobian ---------------------------------------------------------------------------
    def _jacobian_parts(self):
        """Compiled [d qdot/dx ; d(r - K z)/dx] with z = (u', -lambda) as extra inputs: from
        K(x) z(x) = r(x), K dz/dx = d(r - K z)/dx at fixed z. The derivatives are taken in symengine
        (sympy's took ~6 s on the 10-link pendulum)."""
        eq, n, m = self.equations, self.n, self.m
        k = n + m
        z = [sym(f"__z{i}") for i in range(k)]
        K, r = self._saddle_exprs()
        core = [self._numeric(e) for e in list(eq.qdot) + _flat(K) + list(r)]
        state = list(eq.q) + list(eq.u)
        if se is not None:
            core, zs, xs = to_symengine(core), to_symengine(z), to_symengine(state)
        else:  # pragma: no cover - without symengine
            zs, xs = z, state
        qdot, Kf, r = core[:n], core[n:n + k * k], core[n + k * k:]
        resid = [r[i] - sum((Kf[i * k + j] * zs[j] for j in range(k)), 0 * zs[0]) for i in range(k)]
        exprs = [e.diff(xj) for e in qdot for xj in xs] + [e.diff(xj) for e in resid for xj in xs]
        return compile_vector(self._args + tuple(z), exprs, self.backend)

    def jacobian(self, t, x) -> np.ndarray:
        """d rhs / d x (2n x 2n), exact: compiled derivatives of M, f, A, c and qdot combined by
        the implicit-function rule for the saddle-point system."""
        self.counters["jacobian"] += 1
        n, m = self.n, self.m
        f = self._get("jacobian", self._jacobian_parts)
        point = self._point(t, x)
        qdot, K, r = self._split(self._core(point))
        lu, piv, info = dgetrf(K)                        # one factorization for both solves
        d = np.abs(lu.diagonal())
        if info > 0 or not d.min() > SINGULAR_RTOL * d.max():
            self._solve(K, r, t, x)                      # raises, with the detail
        z = dgetrs(lu, piv, r)[0]
        out = f(np.concatenate((point, z)))
        Jq = out[:n * 2 * n].reshape(n, 2 * n)
        G = out[n * 2 * n:].reshape(n + m, 2 * n)
        # K^-1 G through the explicit inverse: a multi-column getrs wakes OpenBLAS threads, which
        # cost up to milliseconds per call on a busy 2-core machine (measured); getri + @ does not
        dz = dgetri(lu, piv)[0][:n] @ G
        return np.vstack((Jq, dz))

    # -- user expressions -----------------------------------------------------------------------
    def _substitute_eliminated(self, expr):
        eq = self.equations
        subs = elimination_subs(eq.eliminated, eq.q, eq.u)
        return expr.xreplace(subs) if subs else expr

    def evaluate(self, expr):
        """A fast callable ``(t, x) -> float`` (or ndarray, for a list of expressions) of any
        expression of (q, u, t, parameters); eliminated coordinates are substituted. ``expr`` may be
        a sympy expression, a list of them, or text in the input language."""
        scalar = not isinstance(expr, (list, tuple, sp.MatrixBase))
        items = [expr] if scalar else list(expr)
        items = [parse(e) if isinstance(e, str) else sp.sympify(e) for e in items]
        items = tuple(self._substitute_eliminated(e) for e in items)
        f = self._get(("evaluate", items), lambda: self._compile(list(items)))   # once per expression
        point = self._point
        if scalar:
            return lambda t, x: float(f(point(t, x))[0])
        return lambda t, x: f(point(t, x))

    def __repr__(self):
        return (f"NumericProblem({self.system}, {self.formulation}, n={self.n}, m={self.m}, "
                f"backend={self._core.backend})")
