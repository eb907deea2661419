"""The non-holonomic bracket formulation (seed 002 §2.3–2.5), for any system.

What is computed, in the coordinates (q, u) of TQ' (Q' = the configuration space that remains
after holonomic elimination, ``reduce_model``):

* Symplectic form.  The Legendre map FL: (q, u) -> (q, p = dL/du) = (q, K(q) u + p0(q)) pulls the
  canonical form w_Q = dq^i ^ dp_i back to TQ'.  With p0 = 0 (every bundled system) FL is the
  kinetic-energy metric K(q) of Q' itself, as §2.3 says.  K is the metric *after* elimination:
  for the disc it couples g and h through y = R sqrt(g^2 + h^2), so w is not the constant form
  (3.12) of TQ restricted to TQ'.
* Poisson bracket, with the thesis's sign (2.26): [f1, f2] = <df2 | X_f1>, X_f _| w = df, which is
  the negative of the usual bracket; motions satisfy z' = [E, z] without constraints.  In (q, u):
      [q^i, q^j] = 0,   [q^i, u^j] = -K^{-1}_{ij},
      [u^i, u^j] = (N K^{-1} - (N K^{-1})^T)_{ij},   N_{ia} = (K^{-1} (dK/dq^a u + dp0/dq^a))_i,
  so [f1, f2] = grad f1^T Pi grad f2 with the (almost-)Poisson tensor Pi of these entries.
* Constraints.  Each nonholonomic row c_k(q, u) = A_k(q) u and each *kept* holonomic constraint
  phi_k(q) = 0 through its differentiated row c_k = (dphi_k/dq) u (the velocity-level constraint
  that the motion must satisfy on phi = 0), give two one-forms on TQ':
      dc_k   (its differential, so that the flow is tangent to D = {c = 0}), and
      tau*phi_k = A_k(q) dq   (the pull-back of the constraint one-form phi_k = A_k dq on Q', so
                               that the base velocity of the flow lies in D).
  Kept holonomic constraints need nothing more: on D, d/dt phi = c = 0, so a motion that starts
  on phi = 0 stays there.  Affine constraints (b != 0) and time-dependent kinetic energies are
  outside the thesis's setting: the formulation raises NotApplicable for them.
* The matrix A of (2.31), rows/columns ordered (c_1..c_m, tau*phi_1..tau*phi_m):
      A_ij = [alpha_i, alpha_j] = <alpha_j | X_alpha_i>
  (this is the convention of the worked example (3.43)–(3.44); it is the transpose, i.e. the
  negative, of the literal index order printed in (2.31)).  Its block [tau*phi, tau*phi] is zero
  (X_{tau*phi} is vertical and tau*phi horizontal), and its block [c_i, tau*phi_j] is
  S = A K^{-1} A^T, so A is invertible exactly when the constraint rows are independent.
* The bracket (2.35) with that A:
      {f1, f2} = [f1, f2] - sum_ij [f2, alpha_i] (A^{-1})_ij [f1, alpha_j]
               = grad f1^T Pi_D grad f2,    Pi_D = Pi - Pi Xi A^{-1} Xi^T Pi,
  where Xi has the covectors alpha as columns.  {f, alpha_k} = 0 for every f.
* Equations of motion z' = {E, z} for every coordinate function z = q^i, u^i, E = u.dL/du - L.
  Non-conservative forces Q (generalized, on the reduced coordinates): the unconstrained forced
  field is X_E + Z_Q with Z_Q _| w = -tau*(Q dq), i.e. Z_Q = (K^{-1} Q)^i d/du^i (the dp-component
  Q of Hamilton's equations).  The constrained field is the projection onto H = F ∩ TD along the
  w-orthogonal H^w = span{X_alpha}:
      Y = P_H (X_E + Z_Q),   P_H X = X + Pi^T Xi A^{-1} Xi^T X   (see ``project``),
  so z' = {E, z} + <dz | P_H Z_Q>.  Its base part is q' = u - K^{-1} A^T (A K^{-1} A^T)^{-1} A u:
  u on D (and only there; off D the projection shows, e.g. the disc's x' = xdot - c/5).
  On D this equals Lagrange–d'Alembert with multipliers: the LdA field lies in H and differs
  from X_E + Z_Q by a constraint force along X_{tau*phi} in H^w, and H ∩ H^w = 0.

Public API (module level; functions of TQ' are sympy expressions in the reduced coordinates q and
velocities dot(q), or strings in the expression language; eliminated coordinates are substituted):
    bracket_structure(model) -> BracketStructure    (cached per system file)
    poisson_bracket(model, f1, f2) -> sympy expr     [f1, f2]
    nonholonomic_bracket(model, f1, f2) -> sympy expr {f1, f2}   (2.35)
    jacobi_defect(model, f1, f2, f3, points) -> numpy array, one value per point, of
        {f1,{f2,f3}} + {f2,{f3,f1}} + {f3,{f1,f2}}; points: an int (that many random admissible
        states, seeded) or a sequence of states (dicts by state name, or arrays in (q, u) order)
    random_admissible_states(model, count, seed=0, base=None) -> list of dicts
    calculate_bracket(model) -> Equations            (registered as formulation "bracket")
The claims engine can use ``Equations.extra["bracket"]`` (the BracketStructure) directly:
``.poisson(f1, f2)``, ``.nonholonomic(f1, f2)``, ``.rate(z)`` ({E, z} + force term), ``.A``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..input.expr import TIME, parse, to_text
from .common import bracket_applicability, elimination_subs, parameter_subs, reduce_model, tidy
from .equations import NotApplicable
from .equations import Equations
from ..input.regularity import onto_holonomic
from ..input.zero import numerically_zero

__all__ = ["BracketStructure", "bracket_structure", "poisson_bracket", "nonholonomic_bracket",
           "jacobi_defect", "random_admissible_states", "calculate_bracket"]


def _small(expr, limit: int = 40):
    """Cheap tidying: ``simplify`` only for small expressions (it can take seconds on middling
    trigonometric ones), ``cancel`` for middling ones, nothing for large ones."""
    expr = sp.sympify(expr)
    if expr.is_Number:
        return expr
    ops = sp.count_ops(expr)
    if ops <= limit:
        return tidy(expr, limit)
    if ops <= 10 * limit:
        return sp.cancel(expr)
    return expr


def _compact(expr):
    """The smallest of expr, together(expr) and (for small ones) cancel(expr); full simplification
    only when tiny, nothing past 400 operations (the rolling coin's field has entries of 3800:
    together took 5 s of its 6, and the compiled code does not need it).  (cancel multiplies out
    and makes the disc's accelerations larger.)"""
    expr = sp.sympify(expr)
    ops = sp.count_ops(expr)
    if ops <= 30:
        return tidy(expr, 30)
    if ops > 400:
        return expr
    options = [expr, sp.together(expr)]
    if ops <= 150:
        options.append(sp.cancel(expr))
    return min(options, key=sp.count_ops)


@dataclass(frozen=True, eq=False)
class BracketStructure:
    """Everything the bracket formulation needs, in the coordinates (q, u) of TQ'."""
    red: object                     # nhstudy.derive.common.Reduced
    K: sp.Matrix                    # kinetic-energy metric of Q' (n x n)
    Kinv: sp.Matrix
    p0: sp.Matrix                   # dL/du at u = 0 (zero for natural systems)
    Pi: sp.Matrix                   # Poisson tensor in (q, u), thesis sign: [f1, f2] = grad f1^T Pi grad f2
    alphas: tuple                   # covectors (2n x 1 Matrices): dc_1..dc_m, tau*phi_1..tau*phi_m
    alpha_names: tuple
    A: sp.Matrix                    # (2.31): A_ij = [alpha_i, alpha_j]
    Ainv: sp.Matrix
    energy: sp.Expr                 # E = u.dL/du - L

    @property
    def q(self):
        return self.red.q

    @property
    def u(self):
        return self.red.u

    @property
    def z(self):
        return tuple(self.red.q) + tuple(self.red.u)

    # -- inputs -------------------------------------------------------------------------------
    def function(self, f) -> sp.Expr:
        """A function of TQ': a sympy expression or an expression-language string; eliminated
        coordinates (and their velocities) are replaced by their expressions."""
        e = parse(f) if isinstance(f, str) else sp.sympify(f)
        subs = elimination_subs(self.red.eliminated, self.q, self.u)
        return e.xreplace(subs) if subs else e

    def gradient(self, f) -> sp.Matrix:
        f = self.function(f)
        return sp.Matrix([sp.diff(f, zi) for zi in self.z])

    # -- brackets -----------------------------------------------------------------------------
    def _pair(self, a: sp.Matrix, b: sp.Matrix) -> sp.Expr:
        """a^T Pi b for covectors a, b, using the structure of Pi (zero qq block)."""
        return (a.T * self.Pi * b)[0, 0]

    def poisson(self, f1, f2) -> sp.Expr:
        """[f1, f2] = <df2 | X_f1> (the thesis's sign, the negative of the usual bracket)."""
        return _small(self._pair(self.gradient(f1), self.gradient(f2)))

    def _projection_terms(self, a: sp.Matrix, b: sp.Matrix) -> sp.Expr:
        if not self.alphas:
            return sp.Integer(0)
        left = sp.Matrix([[self._pair(a, al) for al in self.alphas]])        # [f1, alpha_j]
        right = sp.Matrix([self._pair(b, al) for al in self.alphas])         # [f2, alpha_i]
        return (right.T * self.Ainv * left.T)[0, 0]

    def nonholonomic(self, f1, f2) -> sp.Expr:
        """{f1, f2} of (2.35): [f1, f2] - sum_ij [f2, alpha_i] (A^-1)_ij [f1, alpha_j]."""
        a, b = self.gradient(f1), self.gradient(f2)
        return _small(self._pair(a, b) - self._projection_terms(a, b))

    # -- vector fields ------------------------------------------------------------------------
    def hamiltonian_field(self, f) -> sp.Matrix:
        """X_f, components in (q, u): X_f = Pi^T grad f (so that <dg | X_f> = [f, g])."""
        return self.Pi.T * self.gradient(f)

    def project(self, X: sp.Matrix) -> sp.Matrix:
        """P_H X: subtract the part along H^w = span{X_alpha} so that <alpha_j | P_H X> = 0.

        X_alpha = Pi^T alpha; with Y = X - sum_k mu_k X_alpha_k, <alpha_j | Y> = 0 gives
        sum_k <alpha_j | X_alpha_k> mu_k = <alpha_j | X>, and <alpha_j | X_alpha_k> = A_kj,
        so mu = A^-T <alpha | X> = -A^-1 <alpha | X>."""
        if not self.alphas:
            return X
        Xi = sp.Matrix.hstack(*self.alphas)
        rhs = Xi.T * X
        mu = -(self.Ainv * rhs)
        return X - self.Pi.T * Xi * mu

    def vector_field(self, forces: bool = True) -> sp.Matrix:
        """Y = P_H (X_E + Z_Q): the bracket's (q', u'), 2n components."""
        X = self.hamiltonian_field(self.energy)
        if forces and any(Qi != 0 for Qi in self.red.Q):
            n = len(self.q)
            Z = sp.zeros(2 * n, 1)
            Z[n:, 0] = self.Kinv * self.red.Q
            X = X + Z
        return self.project(X)

    def rate(self, z, forces: bool = True) -> sp.Expr:
        """d/dt z along the bracket's flow: {E, z} (+ <dz | P_H Z_Q> with forces)."""
        grad = self.gradient(z)
        f = self.function(z)
        Y = self.vector_field(forces) if forces else self.project(self.hamiltonian_field(self.energy))
        return (grad.T * Y)[0, 0] + sp.diff(f, TIME)

    def record(self) -> dict:
        """A small JSON-able description (expressions in the input language)."""
        return {
            "convention": "[f1, f2] = <df2 | X_f1> (negative of the usual bracket); z' = {E, z}; "
                          "A_ij = [alpha_i, alpha_j], alpha = (dc_1..dc_m, tau*phi_1..tau*phi_m)",
            "alphas": list(self.alpha_names),
            "A": [[to_text(self.A[i, j]) for j in range(self.A.cols)] for i in range(self.A.rows)],
            "metric": [[to_text(self.K[i, j]) for j in range(self.K.cols)] for i in range(self.K.rows)],
            "forces": "projected: P_H (K^-1 Q) d/du" if any(Qi != 0 for Qi in self.red.Q) else None,
        }


_CACHE: dict = {}


def bracket_structure(model) -> BracketStructure:
    """The bracket structure of a model (cached per system file, content and parameter values)."""
    values = tuple(sorted(getattr(model, "parameter_values", {}).items()))
    key = (getattr(model, "path", None), getattr(model, "sha256", None), model.name, values)
    if key[1] is not None and key in _CACHE:
        return _CACHE[key]
    bs = _build(model)
    if key[1] is not None:
        _CACHE[key] = bs
    return bs


def _build(model) -> BracketStructure:
    red = reduce_model(model)
    q, u = red.q, red.u
    n = len(q)
    L = red.L
    if why := bracket_applicability(red):
        raise NotApplicable(why)
    K = sp.Matrix([[_small(sp.diff(L, ui, uj)) for uj in u] for ui in u])
    if any(K[i, j].has(*u) for i in range(n) for j in range(n)):
        raise NotApplicable("the kinetic energy is not quadratic in the velocities")
    zero = {ui: 0 for ui in u}
    p0 = sp.Matrix([_small(sp.diff(L, ui).xreplace(zero)) for ui in u])
    Kinv = _inverse(K)
    uvec = sp.Matrix(u)
    # N_{ia} = (K^-1 (dK/dq_a u + dp0/dq_a))_i
    N = sp.zeros(n, n)
    for a, qa in enumerate(q):
        dK = K.diff(qa)
        dp0 = p0.diff(qa)
        if dK.is_zero_matrix and dp0.is_zero_matrix:
            continue
        col = Kinv * (dK * uvec + dp0)
        for i in range(n):
            N[i, a] = _small(col[i])
    NK = N * Kinv
    Pvv = (NK - NK.T).applyfunc(_small)
    Pi = sp.zeros(2 * n, 2 * n)
    Pi[:n, n:] = -Kinv
    Pi[n:, :n] = Kinv
    Pi[n:, n:] = Pvv
    energy = tidy(sum((sp.diff(L, ui) * ui for ui in u), sp.Integer(0)) - L)

    m = red.A.rows
    dcs, taus, names = [], [], []
    for k in range(m):
        row = red.A[k, :]
        c = (row * uvec)[0, 0]
        dcs.append(sp.Matrix([_small(sp.diff(c, qi)) for qi in q] + list(row)))
        taus.append(sp.Matrix(list(row) + [0] * n))
    alphas = tuple(dcs + taus)
    names = tuple([f"c:{nm}" for nm in red.names] + [f"tau*phi:{nm}" for nm in red.names])
    Amat = sp.zeros(2 * m, 2 * m)
    for i in range(2 * m):
        for j in range(i + 1, 2 * m):
            v = _small((alphas[i].T * Pi * alphas[j])[0, 0])
            Amat[i, j], Amat[j, i] = v, -v
    if m:
        P = Amat[:m, :m]
        S = Amat[:m, m:]
        if not Amat[m:, m:].is_zero_matrix:  # pragma: no cover - structural, see the docstring
            raise AssertionError("the [tau*phi, tau*phi] block of A must vanish")
        if numerically_zero(S.det(method="berkowitz"), getattr(model, "parameter_values", None)).zero:
            raise NotApplicable(f"the constraint rows {', '.join(red.names)} are dependent: "
                                f"A K^-1 A^T is singular, so the matrix A of (2.31) has no inverse")
        Sinv = _inverse(S)
        Ainv = sp.zeros(2 * m, 2 * m)
        Ainv[:m, m:] = -Sinv
        Ainv[m:, :m] = Sinv
        Ainv[m:, m:] = (Sinv * P * Sinv).applyfunc(_small)
    else:
        Ainv = sp.zeros(0, 0)
    return BracketStructure(red=red, K=K, Kinv=Kinv, p0=p0, Pi=Pi, alphas=alphas, alpha_names=names,
                            A=Amat, Ainv=Ainv, energy=energy)


def _inverse(M: sp.Matrix) -> sp.Matrix:
    """Inverse of a small symbolic matrix, block-diagonal parts inverted separately."""
    n = M.rows
    if n == 0:
        return M
    # connected components of the sparsity graph
    seen, blocks = set(), []
    for s in range(n):
        if s in seen:
            continue
        stack, comp = [s], []
        seen.add(s)
        while stack:
            i = stack.pop()
            comp.append(i)
            for j in range(n):
                if j not in seen and (M[i, j] != 0 or M[j, i] != 0):
                    seen.add(j)
                    stack.append(j)
        blocks.append(sorted(comp))
    out = sp.zeros(n, n)
    for comp in blocks:
        # adjugate over determinant (Berkowitz: division free): sympy's Gauss–Jordan inverse runs
        # dotprodsimp on every pivot, 41 s of the rolling coin's 48 s for its 2 x 2 A K^-1 A^T
        sub = M.extract(comp, comp)
        det = _small(sub.det(method="berkowitz"), 200)
        adj = sub.adjugate(method="berkowitz")
        for a, i in enumerate(comp):
            for b, j in enumerate(comp):
                out[i, j] = _small(adj[a, b] / det, 200)
    return out


# -- module-level API ---------------------------------------------------------------------------

def poisson_bracket(model, f1, f2) -> sp.Expr:
    """[f1, f2] on TQ' (thesis sign: <df2 | X_f1>, the negative of the usual Poisson bracket)."""
    return bracket_structure(model).poisson(f1, f2)


def nonholonomic_bracket(model, f1, f2) -> sp.Expr:
    """{f1, f2} of seed 002 (2.35), on TQ'; meaningful on the constraint distribution D."""
    return bracket_structure(model).nonholonomic(f1, f2)


def random_admissible_states(model, count: int, seed: int = 0, base=None, spread: float = 1.0,
                             parameters=None, t: float = 0.0, rows: str = "all") -> list:
    """``count`` random states of TQ' on the constraint distribution: q uniform in base +- spread
    (base: {coordinate: value}, default 0), moved onto the kept holonomic constraints phi = 0 by
    Gauss–Newton (minimal-norm steps), u random then projected onto ker A(q) (the kept holonomic
    rows included).  Points where A is rank deficient, Newton fails or the energy is not finite
    are drawn again.  ``rows="holonomic"`` projects u onto the kept holonomic rows only (states of
    T(constraint set) rather than of D).  Returns dicts by state name (q names, then dot(q) names)."""
    red = reduce_model(model)
    q, u = red.q, red.u
    keep = [i for i, k in enumerate(red.kinds) if rows == "all" or k == "holonomic"]
    A = red.A.extract(keep, list(range(len(q)))) if keep else sp.zeros(0, len(q))
    n, m = len(q), A.rows
    subs = parameter_subs(model, parameters)
    args = (TIME,) + tuple(q)
    A_f = sp.lambdify(args, A.xreplace(subs), "numpy")
    E_f = sp.lambdify(args + tuple(u), (red.T + red.V).xreplace(subs), "numpy")
    phis = sp.Matrix(list(red.holonomic.values())).xreplace(subs) if red.holonomic else None
    if phis is not None:
        phi_f = sp.lambdify(args, phis, "numpy")
        J_f = sp.lambdify(args, phis.jacobian(sp.Matrix(q)), "numpy")
    rng = np.random.default_rng(seed)
    centre = np.array([float((base or {}).get(qi.name, 0.0)) for qi in q])
    out, tries = [], 0
    while len(out) < count:
        tries += 1
        if tries > 100 * count + 100:
            raise RuntimeError(f"could not draw {count} admissible states of {model.name} near {base}")
        qv = centre + spread * rng.uniform(-1.0, 1.0, n)
        with np.errstate(all="ignore"):
            if phis is not None:
                qv = onto_holonomic(phi_f, J_f, t, qv, n)
                if qv is None:
                    continue
            uv = rng.normal(size=n)
            if m:
                Am = np.array(A_f(t, *qv), dtype=float).reshape(m, n)
                if not np.all(np.isfinite(Am)):
                    continue
                s = np.linalg.svd(Am, compute_uv=False)
                if s.min() < 1e-6 * max(1.0, s.max()):
                    continue
                uv = uv - np.linalg.pinv(Am) @ (Am @ uv)
            e = float(E_f(t, *qv, *uv))
        if not np.isfinite(e) or abs(e) > 1e6:
            continue
        out.append({**{qi.name: float(v) for qi, v in zip(q, qv)},
                    **{ui.name: float(v) for ui, v in zip(u, uv)}})
    return out


def _state_vector(bs, point) -> np.ndarray:
    if isinstance(point, dict):
        return np.array([float(point[zi.name]) for zi in bs.z])
    return np.asarray(point, dtype=float)


def jacobi_defect(model, f1, f2, f3, points, seed: int = 0, parameters=None, **draw) -> np.ndarray:
    """{f1,{f2,f3}} + {f2,{f3,f1}} + {f3,{f1,f2}} of the nonholonomic bracket at each point.

    ``points``: an int (that many random admissible states, ``random_admissible_states`` with
    ``seed`` and ``draw`` options) or a sequence of states.  Zero (to roundoff) for a Poisson
    bracket; generally nonzero for the almost-Poisson bracket of a nonholonomic system."""
    bs = bracket_structure(model)
    if isinstance(points, int):
        points = random_admissible_states(model, points, seed=seed, parameters=parameters, **draw)
    a, b, c = (bs.function(f) for f in (f1, f2, f3))
    total = (bs.nonholonomic(a, bs.nonholonomic(b, c)) + bs.nonholonomic(b, bs.nonholonomic(c, a))
             + bs.nonholonomic(c, bs.nonholonomic(a, b)))
    subs = parameter_subs(model, parameters)
    fn = sp.lambdify((TIME,) + bs.z, total.xreplace(subs), "numpy")
    return np.array([float(fn(0.0, *_state_vector(bs, p))) for p in points])


def calculate_bracket(model) -> Equations:
    """The formulation "bracket": q' and u' are the components of the bracket's flow
    z' = {E, z} (+ projected forces); mass matrix identity; constraints as in reduce_model."""
    from .lagrange import equations_from_reduced
    bs = bracket_structure(model)
    n = len(bs.q)
    Y = bs.vector_field(forces=True)
    qdot = sp.Matrix([_compact(Y[i]) for i in range(n)])
    forcing = sp.Matrix([_compact(Y[n + i]) for i in range(n)])
    extra = {"record": bs.record(), "bracket": bs}
    return equations_from_reduced(bs.red, "bracket", sp.eye(n), forcing, qdot=qdot, extra=extra)
