"""Reduced eigenvalues and the stability verdict at an (relative) equilibrium.

J = DY, the exact Jacobian of the co-moving field Y = X - sum omega_a xi_a^TQ on TQ' (2n x 2n).
Y is tangent to D = {A(q) u + b(q) = 0, phi(q) = 0}, so J maps T_x D into itself; the lifted
generators xi_a^TQ(x) span the tangent space O of the group orbit, which J maps into itself (into
0 when the group is abelian). The reduced linearization is the induced map on T_x D / O:
with W an orthonormal basis of T_x D orthogonal to O, it is W^T J W (for v in W, J v = W c + O d
with c = W^T J v because W^T O = 0). Dimension 2n - rank(C) - rank(O): 10 - 1 - 2 = 7 for the disc.

Stability (the rule is recorded with every point). With scale = max(1, ||W^T J W||_2), tol the
stated tolerance and r = max Re(lambda):
  * ``unstable``           r > 10 tol scale
  * ``spectrally_stable``  r <= tol scale
  * ``undetermined``       in between, or the point is not a solution to the residual tolerance,
                           or the reduction is not well defined (O or T D not invariant under J
                           to sqrt(tol) relative to ||J||), or the saddle-point matrix
                           [[M, -A^T], [A, 0]] has condition number above 1e12.
"""
from __future__ import annotations

import numpy as np
from scipy.linalg import null_space, orth
from scipy.optimize import linear_sum_assignment

__all__ = ["reduced_linearization", "classify", "match_eigenvalues", "STABILITY_RULE"]

MAX_CONDITION = 1e12     # condition number of [[M, -A^T], [A, 0]] above which nothing is decided

STABILITY_RULE = ("scale = max(1, ||reduced Jacobian||_2), r = max Re(eigenvalue): unstable if r > 10*tol*scale; "
                  "spectrally_stable if r <= tol*scale; undetermined in between, or when the point's residual "
                  "exceeds residual_tol, or when T D or the orbit directions are not invariant under the "
                  "Jacobian to sqrt(tol), or when the mass/constraint matrix has condition number > 1e12")


def reduced_linearization(P, omega, n):
    """(reduced matrix, eigenvalues, diagnostics) at the evaluated point ``P`` (a system Point)."""
    _, DY = P.comoving(omega)
    J = DY[:, :2 * n]
    C = P.C[:, :2 * n]
    if P.phi.size:
        C = np.vstack([C, np.hstack([P.dphi[:, :n], np.zeros((P.phi.size, n))])])
    T = null_space(C, rcond=1e-10) if C.size else np.eye(2 * n)
    O = P.xi if P.xi.size else np.zeros((2 * n, 0))
    O = orth(O, rcond=1e-10) if O.shape[1] else O
    if O.shape[1]:
        O = T @ (T.T @ O)                        # orbit directions lie in T D; keep only that part
        O = orth(O, rcond=1e-10)
        W = null_space(O.T @ T, rcond=1e-10)
        W = T @ W
    else:
        W = T
    norm_J = max(np.linalg.norm(J, 2), 1e-300)
    leak_D = np.linalg.norm(J @ T - T @ (T.T @ J @ T), 2) / norm_J if T.size else 0.0
    leak_O = np.linalg.norm(W.T @ J @ O, 2) / norm_J if O.size and W.size else 0.0
    Jr = W.T @ J @ W
    lam = np.linalg.eigvals(Jr) if Jr.size else np.zeros(0, complex)
    order = np.lexsort((lam.imag, -lam.real))
    lam = lam[order]
    diag = {"dimension": int(Jr.shape[0]), "tangent_dimension": int(T.shape[1]), "orbit_dimension": int(O.shape[1]),
            "invariance_defect": float(max(leak_D, leak_O)), "jacobian_norm": float(np.linalg.norm(Jr, 2)) if Jr.size else 0.0,
            "condition": float(getattr(P, "condition", 1.0))}
    return Jr, lam, diag


def classify(lam, diag, tol: float, residual: float, residual_tol: float):
    """(stability, max_real, reason)."""
    if lam.size == 0:
        return "undetermined", None, "no reduced directions"
    scale = max(1.0, diag["jacobian_norm"])
    r = float(np.max(lam.real))
    if not residual <= residual_tol:
        return "undetermined", r, f"residual {residual:.3g} exceeds {residual_tol:g}"
    if diag.get("condition", 1.0) > MAX_CONDITION:
        return "undetermined", r, (f"the mass/constraint matrix is nearly singular here (condition "
                                   f"{diag['condition']:.3g} > {MAX_CONDITION:g}): the Jacobian is not reliable")
    if diag["invariance_defect"] > np.sqrt(tol):
        return "undetermined", r, (f"the reduction is not well defined here (invariance defect "
                                   f"{diag['invariance_defect']:.3g})")
    if r > 10 * tol * scale:
        return "unstable", r, f"max Re = {r:.6g} > 10*tol*scale = {10 * tol * scale:.3g}"
    if r <= tol * scale:
        return "spectrally_stable", r, f"max Re = {r:.3g} <= tol*scale = {tol * scale:.3g}"
    return "undetermined", r, f"max Re = {r:.3g} is within the tolerance band ({tol * scale:.3g}, {10 * tol * scale:.3g}]"


def match_eigenvalues(sequence, seed=None, at=None):
    """Reorder each eigenvalue array so that index i follows one continuous curve along the family:
    each point's eigenvalues are assigned to the prediction from the previous points (the linear
    extrapolation of the last two, scaled by the family values ``at`` when given, so unequal steps
    and gaps left by points without a solution are extrapolated correctly) by least total distance,
    so curves that cross keep their identity instead of swapping by sorted position. ``sequence``
    is in the order the branch runs (arc order). ``seed``: the spectrum just before the first point
    (the other branch at a fold); it fixes the first point's order only and is not extrapolated
    through (the family value turns back at a fold). None entries pass."""
    out, hist = [], []
    first_seed = np.asarray(seed, complex) if seed is not None and len(seed) else None
    for k, lam in enumerate(sequence):
        if lam is None or len(lam) == 0:
            out.append(lam)
            continue
        lam = np.asarray(lam, complex)
        v = at[k] if at is not None else None
        pred = None
        if hist and len(hist[-1][0]) == len(lam):
            pred = hist[-1][0]
            if len(hist) >= 2 and len(hist[-2][0]) == len(lam):
                (a, va), (b, vb) = hist[-2], hist[-1]
                if v is not None and va is not None and vb is not None and vb != va:
                    pred = b + (b - a) * (v - vb) / (vb - va)
                else:
                    pred = 2 * b - a
        elif not hist and first_seed is not None and len(first_seed) == len(lam):
            pred = first_seed
        if pred is not None:
            cost = np.abs(pred[:, None] - lam[None, :])
            _, cols = linear_sum_assignment(cost)
            lam = lam[cols]
        out.append(lam)
        hist = (hist + [(lam, v)])[-2:]
    return out
