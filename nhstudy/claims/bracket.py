"""``bracket``: the bracket of two functions of TQ' equals an expression.

    bracket: [x, dot(x)]          two expressions (coordinate functions, invariants, ...)
    type: nonholonomic            the bracket (2.35) of seed 002 (default); poisson: [f1, f2];
                                  pairing: <tau*phi(f2) | X_f1>, the entry [f1, tau*phi] of the
                                  matrix A (2.31) for a constraint function f2 linear in the
                                  velocities (tau*phi(f2) = sum_i df2/d dot(q_i) dq_i), as (3.43)
    equals: -4/(5*M)

Both brackets use the thesis's sign ([f1, f2] = <df2 | X_f1>, the negative of the usual one) and
the kinetic-energy metric of the configuration space left after holonomic elimination
(nhstudy.derive.bracket). The comparison is on the constraint distribution D, where the
non-holonomic bracket is defined. The record carries the tool's own value, so a refuted bracket
can be traced back to the Poisson brackets and the matrix A it is built from.
"""
from __future__ import annotations

from .compare import compare, text
from .env import DEFAULT_RTOL

__all__ = ["KEY", "FIELDS", "TYPES", "parse", "check"]

KEY = "bracket"
FIELDS = ("equals", "type", "tol")
TYPES = ("nonholonomic", "poisson", "pairing")


def parse(ck):
    raw = ck.item.get(KEY)
    if not isinstance(raw, list) or len(raw) != 2:
        ck.add(KEY, f"found {raw!r}; expected two functions, as in [x, dot(x)]")
        fs = None
    else:
        fs = [ck.expr(KEY, text=v, path=f"{ck.where}.{KEY}[{i}]", container=raw, ckey=i) for i, v in enumerate(raw)]
    kind = ck.choice("type", TYPES, "nonholonomic")
    rhs = ck.expr("equals")
    tol = ck.number("tol", positive=True)
    if fs is None or any(f is None for f in fs) or rhs is None or kind is None:
        return None
    return {"f": fs, "type": kind, "equals": rhs, "tol": tol}


LABEL = {"nonholonomic": "{f1, f2} (2.35)", "poisson": "[f1, f2]", "pairing": "<tau*phi(f2) | X_f1>"}


def numeric(env) -> bool:
    """Whether the bracket is evaluated numerically at states (nhstudy.numeric.bracket) rather than
    formed symbolically. A claim wants the symbolic bracket (its value goes into the record, so a
    refuted bracket can be traced to its Poisson part and to A): symbolic wherever the derivation
    formed it or could (up to DEFAULT_MAX_DOF coordinates and the default size of M and A)."""
    from ..derive import DEFAULT_MAX_DOF, size_reason
    if env.derivation.status.get("bracket") == "ok":
        return False
    eq = env.derivation.primary
    return len(eq.q) > DEFAULT_MAX_DOF["bracket"] or size_reason("bracket", eq) is not None


def check(spec, env, assume):
    f1, f2 = (env.expand(f, assume) for f in spec["f"])
    if numeric(env):
        return _check_numeric(spec, env, assume, f1, f2)
    from ..derive.bracket import bracket_structure
    from ..derive.common import tidy
    bs = bracket_structure(env.model)
    if spec["type"] == "nonholonomic":
        tool = bs.nonholonomic(f1, f2)
    elif spec["type"] == "poisson":
        tool = bs.poisson(f1, f2)
    else:
        import sympy as sp
        n = len(bs.q)
        g2 = bs.function(f2)
        tau_phi = sp.Matrix([sp.diff(g2, ui) for ui in bs.u] + [0] * n)
        tool = tidy((tau_phi.T * bs.hamiltonian_field(f1))[0, 0])     # no simplify: compare decides
    if assume:
        tool = tool.xreplace(assume)
    tool_on_d = env.on_distribution(tool)
    rec = compare([env.expand(spec["equals"], assume)], [tool], env, on_distribution=True, rtol=spec["tol"])
    rec["tool"] = text(tool_on_d)
    rec["detail"] = f"{LABEL[spec['type']]} of the tool, on D: {rec['tool']}; " + rec["detail"]
    if spec["type"] == "nonholonomic":
        # the two parts of (2.35), so a wrong bracket can be traced to its Poisson part or to A
        rec["tool_poisson"] = text(env.on_distribution(bs.poisson(f1, f2)))
        rec["detail"] += f"; the tool's Poisson part [f1, f2] = {rec['tool_poisson']}"
    return rec


def _check_numeric(spec, env, assume, f1, f2):
    """The bracket at the run's random admissible states (on D, the study's parameter values),
    against the claimed expression at the same states: no symbolic inverse of the metric."""
    import numpy as np
    import sympy as sp

    from ..numeric.bracket import numeric_bracket
    from .compare import decide, evaluate_at, sampled_error
    rtol = spec["tol"] if spec["tol"] is not None else DEFAULT_RTOL
    nb = numeric_bracket(env.model)
    value = getattr(nb, spec["type"])
    states = env.states()
    symbols = env.state_symbols()
    claimed = sp.sympify(env.expand(spec["equals"], assume)).xreplace(env.values)
    points = [dict(zip(symbols, (t, *x))) for t, x in states]
    vc = evaluate_at([claimed], symbols, points)[:, 0] if points else np.zeros(0)
    va = np.array([value(f1, f2, t, x) for t, x in states])
    good, used, measured = sampled_error(vc, va)
    where = "random admissible states on the constraint distribution (the study's parameter values)"
    verdict, method, detail = decide(None, False, measured, used, rtol, sampled_what=where, tried=False)
    method = "numeric" if used else method
    tool = (f"evaluated numerically at {len(states)} states ({len(nb.q)} coordinates: the bracket is formed from "
            f"the metric, A and their derivatives at each state, not symbolically)")
    rec = {"difference": None, "verdict": verdict, "method": method, "measured": measured, "tol": rtol,
           "tool": tool, "detail": f"{LABEL[spec['type']]} of the tool, evaluated numerically at each state; {detail}"}
    if used:
        rec["tool_values"] = [float(v) for v in va[good][:3]]
        rec["claimed_values"] = [float(v.real) for v in vc[good][:3]]
    if assume:
        rec["detail"] += "; the assumptions are applied to the functions and the claimed value"
    return rec
