"""``value``: an expression evaluated at a named equilibrium equals a number or an expression.

    value: sqrt(g**2 + h**2)     any expression of the state, parameters, invariants, definitions
    at: rest                     an equilibrium (or relative-equilibrium family) of the study
    equals: 0.3142               a number, or an expression evaluated at the same point
    tol: 1.0e-4                  absolute tolerance on |value - equals| (default 1e-8 max(1, |equals|))
    range: [0.3, 0.7]            optional: only the family points with family value in this range
    change: to_stable            optional: at the located stability changes of the family instead
                                 (to_stable | to_unstable | any, in increasing family value; with
                                 range, the changes located inside it), e.g. a bicycle's weave speed
    branch: "dot(x) > 0"         optional: only the points of this branch of the family
                                 (nhstudy.claims.branches); the record also has a verdict per branch
    at_least: 0                  instead of equals: an inequality, value >= at_least - tol (or
    at_most: 1                   value <= at_most + tol); a number or an expression at the point

For a family every point found is checked; the measured figure is the largest |value - equals|
(for a bound, the largest violation, 0 when it holds). The record gives the range of the value
over the points.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..input.expr import sym

__all__ = ["KEY", "FIELDS", "parse", "check", "points_of", "no_record", "parse_at", "parse_range", "EQUILIBRIUM"]

KEY = "value"
FIELDS = ("at", "equals", "at_least", "at_most", "tol", "range", "change", "branch")
EQUILIBRIUM = "at"          # the spec key naming the equilibrium (per-branch verdicts, nhstudy.claims.branches)
BOUNDS = ("equals", "at_least", "at_most")
CHANGES = {"to_stable": "spectrally_stable", "to_unstable": "unstable", "any": None}


def parse_at(ck, key="at"):
    at = ck.item.get(key)
    if at is None:
        ck.P.add(ck.where, f"required key '{key}' is missing (the name of an equilibrium of the study)", ck.item)
        return None
    if not isinstance(at, str):
        ck.add(key, f"found {at!r}; expected the name of an equilibrium of the study")
        return None
    if ck.names is not None and at not in ck.names.equilibria and at not in getattr(ck.names, "sweeps", ()):
        from ..core.errors import did_you_mean
        known = ck.names.equilibria
        ck.add(key, f"'{at}' is not an equilibrium of this study{did_you_mean(at, known)}; the study's equilibria "
                    f"are {', '.join(known) or '(none)'}")
        return None
    return at


def parse_range(ck):
    r = ck.item.get("range")
    if r is None:
        return None
    if (not isinstance(r, list) or len(r) != 2 or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in r)
            or r[0] >= r[1]):
        ck.add("range", f"found {r!r}; expected [from, to] with from < to, two numbers of the family parameter")
        return None
    return (float(r[0]), float(r[1]))


def parse(ck):
    from .branches import parse_branch
    f = ck.expr(KEY)
    at = parse_at(ck)
    given = [k for k in BOUNDS if k in ck.item]
    if len(given) != 1:
        ck.P.add(ck.where, (f"found {' and '.join(given)}; give one of them" if given else
                            "required key 'equals' is missing") + " (equals: the value; or at_least / at_most: "
                                                                    "a bound)", ck.item)
        bound, rhs = None, None
    else:
        bound = given[0]
        rhs = ck.expr(bound)
    tol = ck.number("tol", positive=True)
    rng = parse_range(ck)
    change = ck.choice("change", tuple(CHANGES))
    branch = parse_branch(ck)
    if f is None or at is None or rhs is None or ("branch" in ck.item and branch is None):
        return None
    return {"f": f, "at": at, "equals": rhs, "bound": bound, "tol": tol, "range": rng, "change": change,
            "branch": branch}


def changes_of(env, name, kind, rng=None, branch=None):
    """(the located stability changes of an equilibrium record, or of an equilibrium sweep's rows, as
    points; the number not located). A sweep's change carries its row's parameter values; its
    state is the family value (the family expression is what the claim evaluates there). A change
    along a parameter's family has that parameter at the change's family value."""
    sweep = (getattr(env, "sweeps", None) or {}).get(name)
    rec = env.equilibria.get(name) if sweep is None else None
    if rec is None and sweep is None:
        return None, 0
    want = CHANGES[kind]
    found = [c for c in (rec or sweep).get("changes" if sweep is None else "boundaries", [])
             if want is None or c.get("to") == want]
    if rng is not None:
        found = [c for c in found if c.get("at") is None or rng[0] <= c["at"] <= rng[1]]
    if sweep is not None:
        good = [{"family": c["at"], "state": {}, "status": "ok", "parameters": dict(c.get("values", {})),
                 "family_value": c["at"]} for c in found if c.get("status") == "ok"]
    else:
        # along a parameter's family the parameter is the family value there, as at the family's points
        param = (rec.get("family") or {}).get("parameter") if isinstance(rec.get("family"), dict) else None
        good = [{"family": c["at"], "state": c["state"], "status": "ok",
                 "parameters": {param: c["at"]} if param else {}} for c in found if c.get("status") == "ok"]
    if branch is not None:
        good = [p for p in good if branch.selects(env, p)]
    return good, len(found) - len(good)


def points_of(env, name, rng=None, branch=None):
    """(points with a state, number without one) of an equilibrium record, within a family range
    and a branch (nhstudy.claims.branches: a sign condition or a continuation branch)."""
    rec = env.equilibria.get(name)
    if rec is None:
        return None, 0
    pts = rec.get("points", []) if isinstance(rec, dict) else []
    if rng is not None:
        pts = [p for p in pts if p.get("family") is not None and rng[0] <= float(p["family"]) <= rng[1]]
    good = [p for p in pts if isinstance(p.get("state"), dict) and p["state"] and p.get("status", "ok") == "ok"]
    bad = [p for p in pts if not any(p is g for g in good)]
    if branch is not None:
        from .branches import Continuation
        good = [p for p in good if branch.selects(env, p)]
        # a point without a solution has no state to test a sign on; a continuation branch has its number
        bad = [p for p in bad if isinstance(branch, Continuation) and branch.selects(env, p)]
    return good, len(bad)


def no_record(spec) -> dict:
    """The undetermined record of a claim whose equilibrium ``spec['at']`` was not computed in this run."""
    return {"verdict": "undetermined", "measured": None,
            "detail": f"the equilibrium '{spec['at']}' has no record in this run (was it computed?)"}


def _value(env, expr, state, parameters=None):
    return _evaluator(env, expr)(state, parameters)


def _evaluator(env, expr):
    """``(state, parameters) -> value`` of ``expr``: compiled once (numpy, complex arithmetic, so a
    square root of a negative number is complex, not an error) and evaluated at every point; the
    value is real, or NaN where it is not (imaginary part above 1e-12). Substituting and evaluating
    symbolically at each of a family's points took 20 of the disc's 31 claim seconds."""
    e = sp.sympify(expr)
    free = sorted(e.free_symbols, key=lambda s: s.name)
    f = sp.lambdify(free, e, modules=["numpy"])
    base = {k: complex(v) for k, v in env.values.items()}

    def at(state, parameters=None):
        vals = dict(base)
        vals.update({sym(k): complex(v) for k, v in (parameters or {}).items()})
        vals.update({sym(k): complex(v) for k, v in state.items()})
        missing = [s.name for s in free if s not in vals]
        if missing:
            raise ValueError(f"names without a value at the point: {', '.join(sorted(missing))}")
        with np.errstate(all="ignore"):
            c = complex(f(*[vals[s] for s in free]))
        return c.real if abs(c.imag) < 1e-12 and np.isfinite(c.real) else float("nan")
    return at


def check(spec, env, assume):
    change = spec.get("change")
    branch = spec.get("branch")
    if change is not None:
        pts, missing = changes_of(env, spec["at"], change, spec["range"], branch)
    else:
        pts, missing = points_of(env, spec["at"], spec["range"], branch)
    if pts is None:
        return no_record(spec)
    if not pts:
        where = (" in the range" if spec["range"] else "") + (f" on the branch {branch.label}" if branch else "")
        if change is not None:
            return {"verdict": "undetermined", "measured": None,
                    "detail": f"'{spec['at']}' has no located stability change ({change}){where}"
                              + (f"; {missing} change(s) could not be located" if missing else "")}
        return {"verdict": "undetermined", "measured": None,
                "detail": f"'{spec['at']}' has no point with a solution{where} ({missing} point(s) without one)"}
    bound = spec.get("bound", "equals")
    f, c = env.expand(spec["f"], assume), env.expand(spec["equals"], assume)
    errs, vals, want, fam = [], [], [], []
    sweep_family = None
    if (getattr(env, "sweeps", None) or {}).get(spec["at"]) is not None:
        sweep_family = env.sweeps[spec["at"]].get("family_axis")
    f_at, c_at = _evaluator(env, f), _evaluator(env, c)
    for p in pts:
        if sweep_family is not None:      # a sweep's change: the claim's expression is the family's value
            v = float(p["family_value"])
            w = c_at({}, p.get("parameters"))
        else:
            v, w = f_at(p["state"], p.get("parameters")), c_at(p["state"], p.get("parameters"))
        vals.append(v)
        want.append(w)
        fam.append(p.get("family"))
        errs.append(abs(v - w) if bound == "equals" else max(w - v, 0.0) if bound == "at_least" else max(v - w, 0.0))
    errs = np.array(errs)
    finite = np.isfinite(errs)
    if not finite.any():
        return {"verdict": "undetermined", "measured": None,
                "detail": "the expression is not real at any point of the equilibrium"}
    tol = spec["tol"] if spec["tol"] is not None else 1e-8 * max(1.0, max(abs(w) for w in want if np.isfinite(w)))
    worst = int(np.nanargmax(np.where(finite, errs, -1)))
    measured = float(errs[worst])
    verdict = "confirmed" if measured <= tol and finite.all() else "refuted" if measured > tol else "undetermined"
    where = f"{len(pts)} point(s)" + (f" (family {min(x for x in fam if x is not None):.4g} to "
                                     f"{max(x for x in fam if x is not None):.4g})"
                                     if len(pts) > 1 and all(x is not None for x in fam) else "")
    if change is not None:
        where = (f"the located stability change ({change}) at family value {fam[0]:.12g}" if len(pts) == 1 else
                 f"{len(pts)} located stability changes ({change})")
    if branch is not None:
        where += f" on the branch {branch.label}"
    real = [v for v in vals if np.isfinite(v)]
    span = [min(real), max(real)] if real else None
    what = {"equals": "largest |value - claimed|", "at_least": "largest shortfall below the bound",
            "at_most": "largest excess over the bound"}[bound]
    rec = {"verdict": verdict, "method": "numeric", "measured": measured, "tol": tol, "samples": len(pts),
           "value": vals[0] if len(pts) == 1 else None, "value_range": span,
           "detail": (f"at {where} of '{spec['at']}': {what} = {measured:.3g} "
                      f"(tolerance {tol:g}); at the worst point the tool has {vals[worst]:.10g}, the claim "
                      f"{'' if bound == 'equals' else 'bound '}{want[worst]:.10g}"
                      + (f", family value {fam[worst]:.6g}" if fam[worst] is not None else "")
                      + (f"; over the points the value runs from {span[0]:.4g} to {span[1]:.4g}"
                         if span and len(pts) > 1 else "")
                      + (f"; {missing} point(s) without a solution skipped" if missing else ""))}
    if verdict == "refuted":
        rec["difference"] = f"{vals[worst] - want[worst]:.10g}"
    return rec
