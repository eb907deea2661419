"""``flow``: the velocities of a Hamiltonian flow at the momenta p = dS/dq of a generating function.

    flow: {dot(x): alpha1*cos(phi)}   the claimed velocities; a dot(q) on a right side is the
                                      flow's velocity too (dot(x) = dot(theta)*cos(phi))
    generating: theta*alpha1 + ...    S(q, constants, t): the momenta are p = dS/dq
    hamiltonian: (p_theta**2 + ...)/2 optional: the H whose flow q' = dH/dp is meant (a paper's
                                      H); default the system's own (nhstudy.derive.hamiltonian)
    constants: [alpha1, alpha2, ...]  the constants S and H may use
    relations: {alpha3: alpha1/alpha2}  optional: relations the paper sets among the constants,
                                      substituted on both sides before comparing
    tol: 1.0e-8

This is the step of a Hamilton-Jacobi derivation that substitutes p = dS/dq into q' = dH/dp
(seed 001 (62)-(69)); the tool differentiates H itself. Whether the H is the system's is another
claim (``matrix: hamiltonian``), and so is whether S solves the Hamilton-Jacobi equation
(``hamilton_jacobi``).
"""
from __future__ import annotations

import sympy as sp

from ..derive.hamiltonian import momentum_symbols
from ..input.expr import sym, vel
from .compare import compare, text
from .spec import IDENT_RE, momentum_name

__all__ = ["KEY", "FIELDS", "parse", "check"]

KEY = "flow"
FIELDS = ("generating", "hamiltonian", "constants", "relations", "tol")


def parse(ck):
    consts = ck.name_list("constants")
    names = ck.names
    S = ck.expr("generating", extra=consts, positions_only=True)
    H = None
    if "hamiltonian" in ck.item:
        moms = {momentum_name(c) for c in (names.coordinates if names is not None else ())}
        H = ck.expr("hamiltonian", extra=moms | set(consts))
    raw = ck.item.get(KEY)
    claimed = {}
    if not isinstance(raw, dict) or not raw:
        ck.add(KEY, f"found {raw!r}; expected a mapping velocity: expression, such as {{dot(x): alpha1*cos(phi)}}")
    else:
        coords = names.free if names is not None else None
        for k, v in raw.items():
            c = str(k)[4:-1] if isinstance(k, str) and k.startswith("dot(") and k.endswith(")") else None
            if c is None or (coords is not None and c not in coords):
                from ..core.errors import did_you_mean
                keys = [f"dot({q})" for q in coords] if coords is not None else []
                ck.P.add(f"{ck.where}.{KEY}.{k}", f"'{k}' is not the velocity of a coordinate"
                         + did_you_mean(str(k), keys) + (f"; expected one of {', '.join(keys)}" if keys else ""),
                         raw, k)
                continue
            e = ck.expr(KEY, text=v, path=f"{ck.where}.{KEY}.{k}", container=raw, ckey=k, extra=consts)
            if e is not None:
                claimed[c] = e
    rel = {}
    raw_rel = ck.item.get("relations")
    if raw_rel is not None:
        if not isinstance(raw_rel, dict):
            ck.add("relations", f"found {raw_rel!r}; expected a mapping constant: expression, such as "
                                f"{{alpha3: alpha1/alpha2}}")
        else:
            for k, v in raw_rel.items():
                if k not in consts:
                    ck.P.add(f"{ck.where}.relations.{k}", f"'{k}' is not one of the claim's constants "
                                                          f"({', '.join(consts) or 'none'})", raw_rel, k)
                    continue
                e = ck.expr("relations", text=v, path=f"{ck.where}.relations.{k}", container=raw_rel, ckey=k,
                            extra=[c for c in consts if c != k], positions_only=True)
                if e is not None:
                    rel[sym(k)] = e
    tol = ck.number("tol", positive=True)
    if S is None or not claimed or (isinstance(raw, dict) and len(claimed) != len(raw)) \
            or (isinstance(raw_rel, dict) and len(rel) != len(raw_rel)) or ("hamiltonian" in ck.item and H is None):
        return None
    if not all(IDENT_RE.match(c) for c in consts):    # pragma: no cover - name_list checked them
        return None
    return {"flow": claimed, "S": S, "H": H, "relations": rel, "tol": tol}


def check(spec, env, assume):
    ham = env.equations("hamiltonian")
    q = list(ham.q)
    ps = momentum_symbols(q)
    S = env.expand(spec["S"], assume)
    own = spec["H"] is None
    H = ham.extra["H"] if own else env.expand(spec["H"], assume)
    if assume:
        H = H.xreplace(assume)
    grad = {p: sp.diff(S, qi) for p, qi in zip(ps, q)}
    field = {qi.name: sp.diff(H, p).xreplace(grad) for qi, p in zip(q, ps)}
    on_flow = {vel(name): v for name, v in field.items()}
    rel = spec["relations"]

    def settle(e):
        e = sp.sympify(e)
        for _ in range(len(rel) + 1):
            e = e.xreplace(rel)
        return e

    keys = list(spec["flow"])
    claimed = [settle(env.expand(spec["flow"][k], assume).xreplace(on_flow)) for k in keys]
    actual = [settle(field[k]) for k in keys]
    rec = compare(claimed, actual, env, rtol=spec["tol"])
    which = "the system's own H" if own else "the claim's hamiltonian"
    shown = "; ".join(f"dot({k}) = {text(sp.simplify(a) if sp.count_ops(a) < 200 else a)}"
                      for k, a in zip(keys, actual))
    rec["detail"] = (f"q' = dH/dp of {which} at p = dS/dq" + (" with " + ", ".join(
        f"{k.name} = {text(v)}" for k, v in rel.items()) if rel else "") + f": {shown}; " + rec["detail"])
    if rec["verdict"] == "refuted" and len(keys) > 1:
        wrong = [f"dot({keys[i]})" for i in rec.pop("wrong_entries", [])]
        rec["detail"] += f"; wrong entries: {', '.join(wrong)}"
        rec["difference"] = {f"dot({k})": d for k, d in zip(keys, rec["difference"]) if d != "0"}
    rec["entries"] = [f"dot({k})" for k in keys]
    return rec
