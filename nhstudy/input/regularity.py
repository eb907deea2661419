"""Is the saddle-point matrix [[M, A^T], [A, 0]] of a system regular?

The equations M u' = f + A^T lambda, A u' + c = 0 determine u' and lambda exactly when the
saddle-point matrix is regular, that is when the constraint rows A (nonholonomic rows and the
differentiated kept holonomic rows, after elimination) are independent and M is positive definite
(here: not singular) on ker A. M itself may be singular: a velocity without inertia that a
constraint determines is fine. The affine part b of the rows decides, for dependent rows, whether
they are redundant (b in the range of A) or contradict each other (no velocity satisfies them all).

``saddle_verdict(model)`` evaluates M (from T, by polarization: T is quadratic in u), A and b (from
the rows, affine in u) at the system's parameter values at random positions (on the kept holonomic constraints, by
Gauss-Newton as ``random_admissible_states``; t in [0, 1]). When M, A and b depend on no position
and not on t, one evaluation decides it everywhere (exactly the symbolic verdict); otherwise a
verdict holds "everywhere" when every sampled state gives it (an analytic condition that fails on
a set of positive measure fails identically). A system that is singular only at some states (a
coordinate singularity such as e = 0 below) is accepted: the closed forms show the singular set in
their denominators, and a study whose initial state lies on it is refused there (simulate.initial).

The velocities are scaled by sqrt(M_ii) and the rows normalized before the rank is taken, and M is
divided by its largest entry before its eigenvalues are, so that units and huge values (1e300) do
not decide; states where a value is not
finite are drawn again, and a matrix that is infinite at every sampled state is reported as such.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from .expr import TIME, sym, vel
from .calculus import elimination_subs, numeric_vector, parameter_subs, time_derivative

__all__ = ["SaddleVerdict", "saddle_verdict", "onto_holonomic", "SAMPLES", "MASS_RTOL"]

SAMPLES = 8            # states with finite values that decide a verdict
MIN_SAMPLES = 3        # fewer finite states than this: no verdict (the domain is too small to tell)
RANK_RTOL = 1e-9       # a singular value of the normalized rows below this (relative) is zero
MASS_RTOL = 1e-11      # an eigenvalue of M on ker A, over the largest entry of M, below this is zero
SEED = 20240520


@dataclass(frozen=True)
class SaddleVerdict:
    """Why the saddle-point matrix is singular at every sampled state."""
    kind: str                  # "dependent" | "inconsistent" | "mass" | "infinite"
    rows: tuple = ()           # the constraint names involved (dependent, inconsistent)
    rank: int = 0              # rank of the rows (dependent, inconsistent)
    m: int = 0                 # number of rows
    direction: str = ""        # velocities without inertia, as a combination such as dot(x) - dot(y)
    constrained: bool = False  # M is restricted to ker A (there are constraint rows)
    everywhere: str = ""       # "at every sampled state" or "everywhere" (no position dependence)
    what: str = ""             # infinite: "the mass matrix" or "the constraint rows"
    ratio: float = 0.0         # mass: the inertia along the direction over the largest entry of M


def onto_holonomic(phi_f, J_f, t, qv, n):
    """qv moved onto phi = 0 by Gauss-Newton (minimal-norm steps), or None where it does not converge."""
    for _ in range(50):
        r = np.array(phi_f(t, *qv), dtype=float).ravel()
        if not np.all(np.isfinite(r)) or np.abs(r).max() < 1e-14:
            break
        J = np.array(J_f(t, *qv), dtype=float).reshape(len(r), n)
        qv = qv - np.linalg.pinv(J) @ r
    r = np.array(phi_f(t, *qv), dtype=float).ravel()
    return qv if np.all(np.isfinite(r)) and np.abs(r).max() <= 1e-12 else None


def _mass_matrix(T_f, t, qv, n):
    """M = d2T/du2 at (t, q) from T alone (quadratic in u): (T(u) + T(-u))/2 - T(0) = u.M.u/2."""
    zero = np.zeros(n)
    T0 = float(T_f(t, *qv, *zero)[0])

    def quad(u):
        return (float(T_f(t, *qv, *u)[0]) + float(T_f(t, *qv, *(-u))[0])) / 2 - T0
    eye = np.eye(n)
    diag = [2 * quad(eye[i]) for i in range(n)]
    M = np.diag(diag)
    for i in range(n):
        for j in range(i + 1, n):
            M[i, j] = M[j, i] = quad(eye[i] + eye[j]) - diag[i] / 2 - diag[j] / 2
    return M


def _combination(v, names) -> str:
    """A direction as a combination of velocity names, its largest component 1: dot(x) - 2*dot(y)."""
    v = v / v[np.argmax(np.abs(v))]
    terms = []
    for c, name in zip(v, names):
        if abs(c) < 1e-6:
            continue
        sign = "-" if c < 0 else "+"
        mag = "" if abs(abs(c) - 1) < 1e-9 else f"{abs(c):.4g}*"
        terms.append((sign, f"{mag}{name}"))
    text = "".join(f" {s} {t}" for s, t in terms).strip()
    return text[2:] if text.startswith("+ ") else "-" + text[2:] if text.startswith("- ") else text


def _scaled(M, A):
    """M and A in velocities scaled by sqrt(M_ii) (the geometric mean of the others where M_ii = 0),
    so that units do not decide: a mass of 1e3 beside an inertia of 1e-9 is not a singular M."""
    diag = np.abs(np.diag(M))
    live = diag > 0
    if not live.any():
        return M, A, np.ones(len(diag))
    d = np.sqrt(np.where(live, diag, np.exp(np.mean(np.log(diag[live])))))
    return M / np.outer(d, d), A / d, d


def _at_state(M, A, b, names, vnames):
    """The verdict at one state (None: regular there)."""
    n, m = M.shape[0], A.shape[0]
    M, A, d = _scaled(M, A)
    null = np.eye(n)
    if m:
        norms = np.linalg.norm(A, axis=1)
        live = norms > 0
        Ah = np.zeros_like(A)
        Ah[live] = A[live] / norms[live, None]
        U, s, vt = np.linalg.svd(Ah)
        rank = int(np.sum(s > RANK_RTOL * max(float(s.max()) if s.size else 0.0, 1e-300)))
        if rank < m:
            Y = U[:, rank:]                       # left null vectors: y^T A = 0
            involved = tuple(names[i] for i in range(m) if np.abs(Y[i]).max() > 1e-6)
            bh = np.where(live, b / np.where(live, norms, 1.0), b)
            scale = float(np.abs(bh).max())
            off = float(np.abs(Y.T @ bh).max()) if scale > 0 else 0.0
            kind = "inconsistent" if off > 1e-9 * scale and off > 0 else "dependent"
            return SaddleVerdict(kind, rows=involved, rank=rank, m=m)
        null = vt[rank:].T
    if null.shape[1] == 0:
        return None
    big = float(np.abs(M).max())
    if big == 0:
        w, vecs = np.zeros(null.shape[1]), np.eye(null.shape[1])
    else:
        Mr = null.T @ (M / big) @ null
        w, vecs = np.linalg.eigh((Mr + Mr.T) / 2)
    k = int(np.argmin(np.abs(w)))
    if abs(w[k]) > MASS_RTOL:
        return None
    return SaddleVerdict("mass", direction=_combination((null @ vecs[:, k]) / d, vnames), constrained=bool(m),
                         ratio=float(abs(w[k])))


def _key(v):
    return (v.kind, v.rows, v.direction) if v is not None else None


def _at(args, exprs):
    """f(*values): the expressions' values (nhstudy.input.calculus.numeric_vector, called by argument)."""
    f = numeric_vector(args, exprs)
    return lambda *values: f(values)


def _system_functions(model):
    """Numeric functions of the system at its parameter values, in the coordinates that remain after
    elimination (substituted, not tidied: ``reduce_model`` multiplies out and simplifies, which
    the numbers do not need): T(t, q, u), the velocity-level rows C(t, q, u) = A u + b (the
    nonholonomic rows, then the differentiated kept holonomic ones, as ``reduce_model`` orders
    them) and the kept holonomic constraints phi(t, q) with their Jacobian (None without any);
    whether none of them depends on q or t; and the row names."""
    free = model.free_coordinates
    q, u = tuple(sym(c) for c in free), tuple(vel(c) for c in free)
    values = parameter_subs(model)
    subs = elimination_subs(model.eliminated, q, u)

    def sub(e):
        return sp.sympify(e).xreplace(subs).xreplace(values)
    T = sub(model.kinetic)
    kept = [h for h in model.holonomic if not h.eliminate]
    phis = [sub(h.expr) for h in kept]
    rows = [sub(c.expr) for c in model.nonholonomic] + [time_derivative(phi, q, u) for phi in phis]
    names = tuple(c.name for c in model.nonholonomic) + tuple(h.name for h in kept)
    moving = set(q) | {TIME}
    constant = not ((T.free_symbols | set().union(*(r.free_symbols for r in rows))) & moving)
    args = (TIME,) + q
    T_f = _at(args + u, [T])
    C_f = _at(args + u, rows) if rows else None
    hol = None
    if phis:
        Phi = sp.Matrix(phis)
        hol = (_at(args, list(Phi)), _at(args, list(Phi.jacobian(sp.Matrix(q)))))
    return q, T_f, C_f, hol, constant, names


def _rows(C_f, t, qv, n, m):
    """(A, b) at (t, q) from the affine rows C = A u + b: b = C(0), A e_j = C(e_j) - b."""
    zero = np.zeros(n)
    b = np.array(C_f(t, *qv, *zero), dtype=float).reshape(m)
    eye = np.eye(n)
    A = np.column_stack([np.array(C_f(t, *qv, *eye[j]), dtype=float).reshape(m) - b for j in range(n)])
    return A.reshape(m, n), b


def saddle_verdict(model, samples: int = SAMPLES, seed: int = SEED) -> SaddleVerdict | None:
    """Why [[M, A^T], [A, 0]] is singular everywhere (at the model's parameter values), or None (it is
    regular at some sampled state, or too few states could be evaluated to tell)."""
    with np.errstate(all="ignore"):
        q, T_f, C_f, hol, constant, names = _system_functions(model)
    n, m = len(q), len(names)
    if n == 0:
        return None
    vnames = tuple(f"dot({s.name})" for s in q)
    rng = np.random.default_rng(seed)
    verdicts, infinite = [], {"the mass matrix": 0, "the constraint rows": 0}
    off = []           # verdicts off the kept holonomic constraints, where no state on them was found
    need = 1 if constant else samples
    for _ in range(6 * samples):
        if len(verdicts) >= need:
            break
        t = float(rng.uniform(0.0, 1.0))
        qv = rng.uniform(-1.0, 1.0, n)
        into = verdicts
        with np.errstate(all="ignore"):
            try:
                if hol is not None and not constant:
                    on = onto_holonomic(*hol, t, qv, n)
                    if on is None and len(off) >= need:
                        continue
                    qv, into = (qv, off) if on is None else (on, verdicts)
                M = _mass_matrix(T_f, t, qv, n)
                Av, bv = _rows(C_f, t, qv, n, m) if m else (np.zeros((0, n)), np.zeros(0))
            except (ZeroDivisionError, ValueError, TypeError, OverflowError, np.linalg.LinAlgError):
                continue
            values = {"the mass matrix": M, "the constraint rows": np.hstack([Av, bv[:, None]])}
            bad = {what: X for what, X in values.items() if not np.all(np.isfinite(X))}
            for what, X in bad.items():
                if not np.any(np.isnan(X)):          # an overflow, not a point outside the domain
                    infinite[what] += 1
            if bad:
                continue
            try:
                into.append(_at_state(M, Av, bv, names, vnames))
            except np.linalg.LinAlgError:
                continue
    verdicts = verdicts or off     # constraints no sampled state satisfies together: judged off them
    everywhere = "everywhere" if constant else "at every sampled state"
    if not verdicts:
        what = next((w for w, k in infinite.items() if k >= MIN_SAMPLES), None)
        return SaddleVerdict("infinite", what=what, everywhere=everywhere) if what else None
    if len(verdicts) < min(need, MIN_SAMPLES) or any(v is None for v in verdicts):
        return None
    first = verdicts[0]
    if not all(_key(v) == _key(first) for v in verdicts):   # singular everywhere, for reasons that vary
        first = next((v for v in verdicts if v.kind != "mass"), first)
    return SaddleVerdict(first.kind, first.rows, first.rank, first.m, first.direction, first.constrained,
                         everywhere, ratio=max(v.ratio for v in verdicts))
