"""The compiled numeric problem: fast callables of (t, x), x = (q, u), built from one ``Equations``.

    q' = qdot(q, u, t)
    [[M, A^T], [A, 0]] [u'; -lambda] = [f; -c]       (c = constraint_bias; M u' = f + A^T lambda)

One compiled function (the core, common subexpressions shared) gives q', K and r; a second one,
generated from K's structure (its structural zeros left out), solves the system unrolled:
M = L D L^T (no square roots), then the Schur complement S = A M^-1 A^T, also L D L^T,

    lambda = -S^-1 (c + A M^-1 f),     u' = M^-1 (f + A^T lambda),

with the smallest pivot of each factorization relative to its largest diagonal entry as a flag. The
second reads the first's output buffer, so ``rhs`` is two native calls and a copy. (Substituting the
entries into the solve would make one function, but its expression, a tree, grows exponentially
with n: a bicycle's did not compile.) Where a flag
is below SINGULAR_RTOL (M singular, or not positive definite, or dependent constraint rows) the same
system is solved by LAPACK's LU with partial pivoting instead, which either solves it (an
indefinite M) or raises SingularSystemError; it is never garbage. Everything else (energy,
residuals, the Jacobian, user expressions) is compiled on first use. No sympy work happens per call.

With backend ``c`` the core and the unrolled solve are also written as one C function
(numeric/native.py) that replaces ``rhs`` on the instance: one call, and this path only off its
fast path.
"""
from __future__ import annotations

import numpy as np
import sympy as sp
from scipy.linalg.lapack import dgesv, dgetrf, dgetri, dgetrs

from ..derive.common import elimination_subs
from ..input.expr import parse, sym
from .backend import compile_vector, se, to_symengine
from .errors import SingularSystemError

__all__ = ["NumericProblem"]

# a pivot of U smaller than this times the largest one counts as singular (LU with partial pivoting)
SINGULAR_RTOL = 1e-13


def _flat(matrix):
    return [matrix[i, j] for i in range(matrix.rows) for j in range(matrix.cols)]


def _ldl(M):
    """L (unit lower, as nested lists) and D of M = L D L^T, unrolled symbolically (no pivoting:
    for the symmetric positive definite M and S = A M^-1 A^T of mechanics)."""
    n = len(M)
    zero = se.sympify(0) if se is not None else 0
    L = [[zero] * n for _ in range(n)]
    D = [zero] * n
    for j in range(n):
        D[j] = M[j][j] - sum((L[j][k] ** 2 * D[k] for k in range(j)), zero)
        for i in range(j + 1, n):
            L[i][j] = (M[i][j] - sum((L[i][k] * L[j][k] * D[k] for k in range(j)), zero)) / D[j]
    return L, D


def _ldl_solve(L, D, b):
    n = len(D)
    zero = se.sympify(0) if se is not None else 0
    y = [zero] * n
    for i in range(n):
        y[i] = b[i] - sum((L[i][k] * y[k] for k in range(i)), zero)
    z = [y[i] / D[i] for i in range(n)]
    x = [zero] * n
    for i in reversed(range(n)):
        x[i] = z[i] - sum((L[k][i] * x[k] for k in range(i + 1, n)), zero)
    return x


def _flag(D, M):
    """The smallest pivot over the largest diagonal entry: > SINGULAR_RTOL for a well-posed solve."""
    if len(D) == 0:
        return se.sympify(1)
    diag = [se.Abs(M[i][i]) for i in range(len(D))]
    return se.Min(*D) / se.Max(*diag) if len(D) > 1 else D[0] / diag[0]


class _Unrolled:
    """The unrolled solve as a compiled function of the core's output vector (one, or rows)."""

    def __init__(self, f, size):
        self._f, self.size = f, size
        self.raw = f.unsafe_real

    def into(self, values, out):
        self.raw(values, out)
        return out

    def __call__(self, values):
        values = np.ascontiguousarray(values, dtype=float)
        if values.ndim > 1:
            return self._f(values)
        return self.into(values, np.empty(self.size))


UNROLLED_MAX = 40        # coordinates plus constraint rows up to which the solve is unrolled


def _structurally_singular(D) -> bool:
    """A pivot that is zero whatever the numbers. The first such pivot is itself exactly 0 (the
    pivots after it, which divide by it, are not looked into: walking their expression trees takes
    minutes on the N-trailer)."""
    return any(d == 0 for d in D)


def _unrolled_exprs(K, n, m, core_size):
    """(arguments, [q', u', flag_M, flag_S, lambda]) of K z = r, symbolic in the core's outputs
    [q', K (row by row), r] (symengine), or None (no symengine, or a system too large to unroll).
    Entries of K that are structurally zero are left out of the factorization. The arguments are
    named o[0], o[1], ..., as the c backend's code reads them (see symengine_vector). None also
    where a pivot is structurally zero (a velocity without inertia that a constraint determines:
    M is singular, the saddle-point matrix is not): LAPACK's LU solves that system."""
    k = n + m
    if se is None or k > UNROLLED_MAX:
        return None
    args = [se.Symbol(f"o[{i}]") for i in range(core_size)]
    zero = se.sympify(0)

    def entry(i, j):
        return args[n + i * k + j] if K[i, j] != 0 else zero
    M = [[entry(i, j) for j in range(n)] for i in range(n)]
    A = [[entry(n + i, j) for j in range(n)] for i in range(m)]
    f = [args[n + k * k + i] for i in range(n)]
    c = [-args[n + k * k + n + i] for i in range(m)]       # r = [f; -c]
    LM, DM = _ldl(M)
    if _structurally_singular(DM):
        return None
    yf = _ldl_solve(LM, DM, f)
    flags = [_flag(DM, M)]
    if m:
        X = [_ldl_solve(LM, DM, A[i]) for i in range(m)]      # columns of M^-1 A^T
        S = [[sum((A[i][q] * X[j][q] for q in range(n)), zero) for j in range(m)] for i in range(m)]
        LS, DS = _ldl(S)
        if _structurally_singular(DS):
            return None
        rhs = [-(c[i] + sum((A[i][q] * yf[q] for q in range(n)), zero)) for i in range(m)]
        lam = _ldl_solve(LS, DS, rhs)
        acc = [yf[q] + sum((X[j][q] * lam[j] for j in range(m)), zero) for q in range(n)]
        flags.append(_flag(DS, S))
    else:
        lam, acc = [], yf
        flags.append(se.sympify(1))
    # q' passed through first, so that rhs returns (a view of) this output itself: no copies
    return args, args[:n] + acc + flags + lam


class NumericProblem:
    """Numeric callables of one formulation's equations with the parameter values substituted, but
    for the ``runtime`` parameters: those stay inputs of the compiled code (a parameter vector, as
    PyDy's), so that :meth:`with_parameters` gives the problem at other values of them without
    compiling again (a study's simulations with their own parameters, a sweep's points)."""

    def __init__(self, equations, parameters: dict, backend: str | None = None, runtime=()):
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
        self.runtime = tuple(runtime)
        unknown = [r for r in self.runtime if r not in self.parameters]
        if unknown:
            raise ValueError(f"runtime parameter(s) {', '.join(unknown)} are not parameters of {eq.system}")
        self._args = (eq.t,) + tuple(eq.q) + tuple(eq.u) + tuple(sym(r) for r in self.runtime)
        self._pvals = np.array([float(self.parameters[r]) for r in self.runtime], dtype=float)
        self._values = {sym(k): sp.Float(v) if not isinstance(v, sp.Basic) else v
                        for k, v in self.parameters.items() if k not in self.runtime}
        self.backend = backend
        n, m = self.n, self.m
        K, r = self._saddle_exprs()
        # one native call gives q', K, r and the power of the forces Q.u (the driver's energy-work
        # integral needs it at every evaluation; its own call cost 7 us against 4 us for rhs)
        core = self._numeric_many(list(eq.qdot) + _flat(K) + list(r) + [eq.power()])
        self._power_at = n + (n + m) ** 2 + n + m
        self._lazy = {}
        self._k = n + m
        self._native = None          # backend c: the whole rhs as one C function (numeric/native.py)
        self.native_note = None      # why backend c was asked for and is not used (None otherwise)
        self._sources = None         # (core, K) while the blocks are C: a pickle compiles them for llvm
        if self._wants_native():
            self._build_native(core, K)
        if self._native is None:
            self._core, self._unrolled = self._compiled_blocks(core, K)
        self._new_buffers()

    def _compiled_blocks(self, core, K):
        """The core and the unrolled solve compiled by symengine (llvm or lambda) or numpy: the
        solve only with symengine (without it, every solve is LAPACK's)."""
        core_f = compile_vector(self._args, core, self.backend)
        solve = _unrolled_exprs(K, self.n, self.m, core_f.size) if core_f.backend in ("llvm", "lambda") else None
        if solve is None:
            return core_f, None
        return core_f, _Unrolled(se.Lambdify(solve[0], solve[1], backend=core_f.backend, cse=True, real=True),
                                 len(solve[1]))

    def _new_buffers(self):
        n = self.n
        self._buf = np.empty(1 + 2 * n + len(self.runtime))   # rhs's input and output buffers (not thread-safe)
        self._buf[1 + 2 * n:] = self._pvals
        self._x_in = self._buf[1:1 + 2 * n]                    # where rhs writes the state
        self._out = np.empty(self._core.size)
        # the native entry points themselves, bound once: rhs is two calls of these and little else
        self._core_call = self._core.raw or self._core.into
        self._unrolled_call = self._unrolled.raw if self._unrolled is not None else None
        self._unrolled_size = self._unrolled.size if self._unrolled is not None else 0
        if self._native is not None:     # rhs is then the C function itself; off its fast path it calls
            self.rhs = self._native.bind(self._buf, self._out, NumericProblem.rhs.__get__(self))   # this class's

    def _build_native(self, core, K):
        """The C function and its two blocks, or (where they cannot be written or built) nothing,
        with a warning that says why: the caller then compiles the llvm path; an optional
        speed-up never stops a run."""
        import warnings
        from .backend import symengine_vector
        from .native import build_native
        solve = _unrolled_exprs(K, self.n, self.m, len(core))
        if solve is None:
            why = (f"{self.n + self.m} coordinates and constraint rows are more than the unrolled solve "
                   f"takes ({UNROLLED_MAX})" if self.n + self.m > UNROLLED_MAX else "symengine is missing"
                   if se is None else "the mass matrix has a structurally zero pivot (a velocity without inertia)")
        else:
            try:
                self._native = build_native(*symengine_vector(self._args, core), *solve, self.n, SINGULAR_RTOL)
                why = None
            except (RuntimeError, ValueError, OSError, ImportError) as exc:
                why = str(exc)
        if why:
            self.native_note = f"backend c not used for {self.system} ({self.formulation}): {why}"
            warnings.warn(f"{self.native_note}; the right-hand side is the llvm path", stacklevel=4)
            return
        self._core, self._unrolled = self._native.core, self._native.solve
        self._sources = (core, K)

    def _wants_native(self):
        from .backend import check_backend, default_backend     # both raise for a backend not to be had
        return (check_backend(self.backend, "compile") if self.backend else default_backend()) == "c"

    def with_parameters(self, values: dict) -> "NumericProblem":
        """The same compiled problem at other values of its runtime parameters (a light copy: the
        compiled code is shared). A parameter that was compiled in as a number cannot change here."""
        fixed = [k for k, v in values.items() if k not in self.runtime and float(v) != float(self.parameters.get(k, v))]
        if fixed:
            raise ValueError(f"{', '.join(fixed)} was compiled in as a number; compile with runtime=({', '.join(fixed)},)"
                             f" to change it without compiling again")
        other = object.__new__(type(self))       # not copy.copy: __getstate__ drops the equations
        other.__dict__.update(self.__dict__)
        other.parameters = {**self.parameters, **{k: float(v) for k, v in values.items()}}
        other._pvals = np.array([float(other.parameters[r]) for r in self.runtime], dtype=float)
        other._new_buffers()
        return other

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
        for bound in ("_core_call", "_unrolled_call", "_x_in", "rhs"):     # rebuilt by __setstate__
            state.pop(bound, None)
        if self._native is not None:  # a built C module stays in its process: the llvm path elsewhere
            if self._lazy.get("_llvm_blocks") is None:
                self._lazy["_llvm_blocks"] = self._compiled_blocks(*self._sources)
            state["_core"], state["_unrolled"] = self._lazy["_llvm_blocks"]
            state["_lazy"] = {k: v for k, v in self._lazy.items() if k != "_llvm_blocks"}
            state["_native"] = state["_sources"] = None
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._new_buffers()          # _x_in is a view of _buf: a pickled pair would come back as two arrays

    def attach(self, equations):
        """Re-attach the symbolic equations after unpickling (see ``__getstate__``)."""
        if equations.state_names != self.state_names or equations.formulation != self.formulation:
            raise ValueError(f"these are the equations of {equations.system}/{equations.formulation}, "
                             f"not of {self.system}/{self.formulation}")
        self.equations = equations
        return self

    def _numeric_many(self, exprs, allowed=()):
        """The expressions with the parameters replaced by their values; refuses any other free
        symbol. For the backends that compile through symengine (llvm, lambda, c) the values are
        substituted there, in the expressions they compile anyway: sympy's xreplace rebuilt every
        product with a number in it, 7 of the 9 s of compiling the 20-link pendulum."""
        from .backend import default_backend, vector_backend      # read at call time, as _wants_native does
        known = {s.name for s in self._args} | {s.name for s in allowed}
        out = None
        if se is not None and vector_backend(self.backend or default_backend()) in ("llvm", "lambda"):
            try:
                values = {se.sympify(k): se.sympify(v) for k, v in self._values.items()}
                out = [se.sympify(e).xreplace(values) for e in exprs]
            except (RuntimeError, TypeError, ValueError, NotImplementedError):  # an object symengine cannot take
                out = None
        if out is None:
            out = [sp.sympify(e).xreplace(self._values) for e in exprs]
        for expr, e in zip(exprs, out):
            extra = {s.name for s in e.free_symbols} - known
            if extra:
                raise ValueError(f"the expression {expr} has symbols that are neither state, time nor a "
                                 f"parameter with a value: {', '.join(sorted(extra))}")
        return out

    def _compile(self, exprs, extra_args=()):
        args = self._args + tuple(extra_args)
        return compile_vector(args, self._numeric_many(exprs, extra_args), self.backend)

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
            return np.concatenate(([float(t)], x, self._pvals))
        tt = np.broadcast_to(np.asarray(t, dtype=float), x.shape[:1])[:, None]
        p = np.broadcast_to(self._pvals, x.shape[:1] + self._pvals.shape)
        return np.concatenate((tt, x, p), axis=1)

    # -- the saddle-point system ----------------------------------------------------------------
    def _split(self, out):
        n, k = self.n, self.n + self.m
        qdot = out[..., :n]
        K = out[..., n:n + k * k].reshape(out.shape[:-1] + (k, k))
        r = out[..., n + k * k:n + k * k + k]
        return qdot, K, r

    def _unrolled_z(self, out):
        """z = (u', -lambda) from the unrolled solve of one core output, or None where its flags say
        the factorizations are not to be trusted (or there is no unrolled solve)."""
        if self._unrolled is None:
            return None
        sol = self._unrolled(out)
        n = self.n
        if not (sol[2 * n] > SINGULAR_RTOL and sol[2 * n + 1] > SINGULAR_RTOL):
            return None
        return np.concatenate((sol[n:2 * n], -sol[2 * n + 2:]))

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
        """(q', K, z = (u', -lambda)): from the unrolled solve, or from LU where its flags say so."""
        out = self._core(self._point(t, x))
        qdot, K, r = self._split(out)
        z = self._unrolled_z(out)
        return qdot, K, z if z is not None else self._solve(K, r, t, x)

    def rhs(self, t, x) -> np.ndarray:
        """(q', u') at one state, the multipliers eliminated (with backend c, the C function itself
        replaces this method on the instance, and calls this one for anything off its fast path)."""
        self._buf[0] = t
        try:
            self._x_in[:] = x
        except ValueError:
            self._point(t, x)            # raises the message that names the state
            raise
        out = self._out
        self._core_call(self._buf, out)
        n = self.n
        if self._unrolled_call is not None:
            sol = np.empty(self._unrolled_size)
            self._unrolled_call(out, sol)
            if sol[2 * n] > SINGULAR_RTOL and sol[2 * n + 1] > SINGULAR_RTOL:     # two native calls sufficed
                return sol[:2 * n]
        res = np.empty(2 * n)
        res[:n] = out[:n]
        _, K, r = self._split(out)
        res[n:] = self._solve(K, r, t, x)[:n]     # LU: an indefinite M is solved; a singular one raises
        return res

    def rhs_and_power(self, t, x):
        """(rhs(t, x), the power Q.u of the forces there): the same native calls as :meth:`rhs`."""
        res = self.rhs(t, x)
        return res, float(self._out[self._power_at])

    def rhs_many(self, t, X, singular="raise") -> np.ndarray:
        """rhs at many states: X has one state per row; t a scalar or one time per row.

        One call of the compiled core and one of the unrolled solve over all rows (symengine loops
        over them natively: ~0.1 us a state against ~3 us for :meth:`rhs`); rows whose pivot flags
        say the unrolled factorization is not to be trusted are solved by LU, one by one, as
        :meth:`rhs` does. ``singular="raise"`` raises SingularSystemError for a singular row;
        ``"nan"`` fills that row with NaN instead (an ensemble finds which member failed and why by
        calling :meth:`rhs` on it)."""
        return self._rhs_many(t, X, singular)[0]

    def rhs_many_and_power(self, t, X, singular="raise"):
        """(rhs_many(t, X), the power Q.u of the forces at each row): the same native calls."""
        res, out = self._rhs_many(t, X, singular)
        return res, np.asarray(out[:, self._power_at], dtype=float).copy()

    def _rhs_many(self, t, X, singular):
        X = np.asarray(X, dtype=float)
        if X.ndim != 2:
            X = np.atleast_2d(X)
        N, n = X.shape[0], self.n
        if X.shape[1] != 2 * n:
            self._point(0.0, X)                     # raises the message that names the state
        # the points built in place (np.broadcast_to and concatenate cost more than the native calls)
        pts = np.empty((N, 1 + 2 * n + len(self.runtime)))
        pts[:, 0] = t
        pts[:, 1:1 + 2 * n] = X
        pts[:, 1 + 2 * n:] = self._pvals
        ts = pts[:, 0]
        out = self._core(pts)
        res = np.empty((N, 2 * n))
        res[:, :n] = out[:, :n]
        if self._unrolled is not None and N:
            sol = self._unrolled(out)
            with np.errstate(invalid="ignore"):
                ok = (sol[:, 2 * n] > SINGULAR_RTOL) & (sol[:, 2 * n + 1] > SINGULAR_RTOL)
            if ok.all():
                res[:, n:] = sol[:, n:2 * n]
                return res, out
            res[ok, n:] = sol[ok, n:2 * n]
        else:
            ok = np.zeros(N, dtype=bool)
        for i in np.flatnonzero(~ok):
            _, K, r = self._split(out[i])
            try:
                res[i, n:] = self._solve(K, r, ts[i], X[i])[:n]
            except SingularSystemError:
                if singular == "raise":
                    raise
                res[i] = np.nan
        return res, out

    def energy_many(self, t, X) -> np.ndarray:
        """The energy at many states (one per row of X), one compiled call."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        f = self._get("energy", lambda: self._compile([self.equations.energy]))
        return np.asarray(f(self._point(np.broadcast_to(np.asarray(t, dtype=float), X.shape[:1]), X)),
                          dtype=float).reshape(X.shape[0])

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
        core = self._numeric_many(list(eq.qdot) + _flat(K) + list(r))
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

    def _repr_html_(self):
        from ..core.notebook import problem_html
        return problem_html(self, self._core.backend)

    def _repr_latex_(self):
        from ..core.notebook import problem_latex
        return problem_latex(self)
