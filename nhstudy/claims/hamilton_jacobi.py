"""``hamilton_jacobi``: a function S(q, constants, t) solves dS/dt + H(q, dS/dq, t) = 0 for the
system's own Hamiltonian H (nhstudy.derive.hamiltonian: the Legendre transform of its L, momenta
``p_<coordinate>``), and optionally generates its motions.

    hamilton_jacobi: theta*alpha1 + ... - t*(alpha1**2 + alpha2**2)/2
    constants: [alpha1, alpha2, alpha3, alpha4]
    generates: true          also claim that S generates the motions: the velocity field
                             q' = dH/dp(q, dS/dq, t) satisfies the constraints, and its material
                             acceleration d/dt q' = dq'/dt + (dq'/dq) q' equals the tool's
                             accelerations (for a complete integral this is Jacobi's theorem,
                             dS/d(alpha) = beta along the motions)
    hamiltonian: ...         optional: another H in the momenta (e.g. the paper's), reported in the
                             detail only; the verdict is about the system's own H
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..derive.hamiltonian import momentum_symbols
from ..input.expr import TIME
from .compare import compare, evaluate_at, generic_points, relative, text
from .env import DEFAULT_RTOL, NUMERIC_SAMPLES
from .spec import momentum_name

__all__ = ["KEY", "FIELDS", "parse", "check"]

KEY = "hamilton_jacobi"
FIELDS = ("constants", "generates", "hamiltonian", "tol")


def parse(ck):
    consts = ck.name_list("constants")
    S = ck.expr(KEY, extra=consts, positions_only=True)
    gen = ck.flag("generates")
    H = None
    if "hamiltonian" in ck.item:
        extra = {momentum_name(c) for c in (ck.names.coordinates if ck.names is not None else ())}
        H = ck.expr("hamiltonian", extra=extra | set(consts))
    tol = ck.number("tol", positive=True)
    if S is None:
        return None
    return {"S": S, "constants": consts, "generates": gen, "H": H, "tol": tol}


def check(spec, env, assume):
    rtol = DEFAULT_RTOL if spec["tol"] is None else spec["tol"]
    ham = env.equations("hamiltonian")
    q, t = list(ham.q), TIME
    ps = momentum_symbols(q)
    S = env.expand(spec["S"], assume)
    H = ham.extra["H"].xreplace(assume) if assume else ham.extra["H"]
    grad = {p: sp.diff(S, qi) for p, qi in zip(ps, q)}
    H_on_S = H.xreplace(grad)
    rec = compare([sp.diff(S, t)], [-H_on_S], env, rtol=rtol)
    parts = [f"dS/dt + H(q, dS/dq, t) with the system's H = {text(H)}: {rec['detail']}"]
    if rec["verdict"] == "refuted":
        rec["difference"] = text(sp.simplify(sp.diff(S, t) + H_on_S)) if sp.count_ops(H_on_S) < 400 else rec["difference"]
    if spec["H"] is not None:
        other = env.expand(spec["H"], assume).xreplace(grad)
        alt = compare([sp.diff(S, t)], [-other], env, rtol=rtol)
        parts.append(f"with the claim's own hamiltonian: {alt['verdict']} ({alt['detail']})")
        rec["with_claimed_hamiltonian"] = alt["verdict"]
    verdicts = [rec["verdict"]]
    if spec["generates"]:
        g = _generates(S, ham, grad, env, rtol, assume)
        parts.append("generates the motions: " + g["detail"])
        verdicts.append(g["verdict"])
        rec["generates"] = g["verdict"]
        if g.get("difference"):
            rec["generates_difference"] = g["difference"]
    rec["verdict"] = ("refuted" if "refuted" in verdicts else
                      "undetermined" if "undetermined" in verdicts else "confirmed")
    rec["detail"] = "; ".join(parts)
    return rec


def _generates(S, ham, grad, env, rtol, assume):
    q, u, t = list(ham.q), list(ham.u), TIME
    # q' = dH/dp at p = dS/dq
    ps = momentum_symbols(q)
    H = ham.extra["H"].xreplace(assume) if assume else ham.extra["H"]
    vfield = [sp.diff(H, p).xreplace(grad) for p in ps]
    vsub = dict(zip(u, vfield))
    eq = env.derivation.primary
    cons = list((eq.constraint_matrix * sp.Matrix(u) + eq.constraint_affine).xreplace(vsub)) if eq.m else []
    c_rec = compare(cons, [0] * len(cons), env, rtol=rtol) if cons else {"verdict": "confirmed", "detail": "no constraints"}
    material = [sp.diff(v, t) + sum(sp.diff(v, qi) * vi for qi, vi in zip(q, vfield)) for v in vfield]
    acc = env.accelerations()
    if acc is not None and assume:
        acc = [a.xreplace(assume) for a in acc]
    if acc is not None:
        a_rec = compare(material, [a.xreplace(vsub) for a in acc], env, rtol=rtol, fixed=env.values)
    else:
        a_rec = _numeric_acc(material, vfield, env, rtol)
    verdict = "refuted" if "refuted" in (c_rec["verdict"], a_rec["verdict"]) else \
        "undetermined" if "undetermined" in (c_rec["verdict"], a_rec["verdict"]) else "confirmed"
    out = {"verdict": verdict,
           "detail": f"the velocity field dH/dp(q, dS/dq) on the constraints: {c_rec['verdict']} "
                     f"({c_rec['detail']}); its acceleration against the tool's: {a_rec['verdict']} ({a_rec['detail']})"}
    if c_rec["verdict"] == "refuted":
        out["difference"] = {"constraints": c_rec.get("difference")}
    return out


def _numeric_acc(material, vfield, env, rtol):
    eq = env.derivation.primary
    syms = sorted(set().union(*(e.free_symbols for e in material + vfield)) - set(env.values) - {TIME}
                  - set(eq.q), key=lambda s: s.name)
    args = [TIME] + list(eq.q) + syms
    pts = generic_points(args, NUMERIC_SAMPLES, env.rng(11))
    vals = evaluate_at([e.xreplace(env.values) for e in vfield + material], args, pts)
    n = eq.n
    errs = []
    for p, v in zip(pts, vals):
        if not np.all(np.isfinite(v)):
            continue
        x = np.concatenate(([p[qi] for qi in eq.q], v[:n].real))
        try:
            a = env.problem.rhs(p[TIME], x)[n:]
        except (ArithmeticError, ValueError):
            continue
        errs.append(float(np.max(relative(v[n:].real, a))))
    if not errs:
        return {"verdict": "undetermined", "detail": "no point could be evaluated"}
    m = max(errs)
    return {"verdict": "confirmed" if m <= rtol else "refuted",
            "detail": f"largest relative difference {m:.3g} at {len(errs)} random points (study parameter values)"}
