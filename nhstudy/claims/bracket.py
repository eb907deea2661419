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


def check(spec, env, assume):
    from ..derive.bracket import bracket_structure
    from ..derive.common import tidy
    bs = bracket_structure(env.model)
    f1, f2 = (env.expand(f, assume) for f in spec["f"])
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
    label = {"nonholonomic": "{f1, f2} (2.35)", "poisson": "[f1, f2]", "pairing": "<tau*phi(f2) | X_f1>"}[spec["type"]]
    rec["detail"] = f"{label} of the tool, on D: {rec['tool']}; " + rec["detail"]
    if spec["type"] == "nonholonomic":
        # the two parts of (2.35), so a wrong bracket can be traced to its Poisson part or to A
        rec["tool_poisson"] = text(env.on_distribution(bs.poisson(f1, f2)))
        rec["detail"] += f"; the tool's Poisson part [f1, f2] = {rec['tool_poisson']}"
    return rec
