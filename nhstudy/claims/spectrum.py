"""``eigenvalues``: the reduced eigenvalues of an equilibrium at one family value are the claimed ones.

    eigenvalues: upright          an equilibria entry of the study
    at: 5.0                       the family value (a grid point of the family; omit it without a family)
    equals: [-14.0783896927982, -0.32286642900409, [-0.77534188219585, 4.46486771378823],
             [-0.77534188219585, -4.46486771378823]]      numbers, or [re, im] pairs
    tol: 1.0e-8                   absolute, per eigenvalue (default 1e-8 max(1, |lambda|))
    branch: "dot(x) > 0"          optional: the point of this branch at that value (default: the
                                  continuation branch the family starts on; nhstudy.claims.branches)

The claimed eigenvalues are matched one to one with the tool's (least total distance); the figure
is the largest |claimed - tool| over the matched pairs. A literature spectrum often leaves out the
eigenvalues that are zero by construction (the direction along a family of relative equilibria, a
conserved quantity): tool eigenvalues left unmatched must be 0 to ``tol``, and the detail says how
many there were. Any other unmatched eigenvalue, or more claimed than computed, refutes.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment

from .value import no_record, parse_at

__all__ = ["KEY", "FIELDS", "parse", "check"]

KEY = "eigenvalues"
FIELDS = ("at", "equals", "tol", "branch")
EQUILIBRIUM = "equilibrium"
GRID_RTOL = 1e-9


def _number(v):
    return not isinstance(v, bool) and isinstance(v, (int, float)) and np.isfinite(v)


def parse(ck):
    from .branches import parse_branch
    at_eq = parse_at(ck, KEY)
    raw = ck.item.get("equals")
    vals = []
    if not isinstance(raw, list) or not raw:
        ck.add("equals", f"found {raw!r}; expected a list of eigenvalues: numbers, or [re, im] pairs")
        return None
    for i, v in enumerate(raw):
        if _number(v):
            vals.append(complex(float(v), 0.0))
        elif isinstance(v, list) and len(v) == 2 and all(_number(x) for x in v):
            vals.append(complex(float(v[0]), float(v[1])))
        else:
            ck.P.add(f"{ck.where}.equals[{i}]", f"found {v!r}; expected a number or [re, im]", raw, i)
            return None
    at = ck.item.get("at")
    if at is not None and not _number(at):
        ck.add("at", f"found {at!r}; expected the family value (a number)")
        return None
    tol = ck.number("tol", positive=True)
    branch = parse_branch(ck)
    if at_eq is None or ("branch" in ck.item and branch is None):
        return None
    return {"equilibrium": at_eq, "at": None if at is None else float(at), "equals": vals, "tol": tol,
            "branch": branch}


def _point(env, spec):
    rec = env.equilibria.get(spec["equilibrium"])
    if rec is None:
        return None, no_record({"at": spec["equilibrium"]})
    branch = spec.get("branch")
    if branch is None:
        pts = [p for p in rec.get("points", []) if p.get("branch", 0) == 0]
    else:
        pts = [p for p in rec.get("points", []) if p.get("status") == "ok" and isinstance(p.get("state"), dict)
               and branch.selects(env, p)]
    v = spec["at"]
    if v is None:
        if len(pts) != 1:
            return None, {"verdict": "undetermined", "measured": None,
                          "detail": f"'{spec['equilibrium']}' is a family: give the family value with at"}
        return pts[0], None
    near = [p for p in pts if p.get("family") is not None and abs(p["family"] - v) <= GRID_RTOL * max(1, abs(v))]
    if not near:
        fam = sorted(p["family"] for p in pts if p.get("family") is not None)
        return None, {"verdict": "undetermined", "measured": None,
                      "detail": f"the family '{spec['equilibrium']}' has no grid point at {v:g} (its grid runs "
                                f"from {fam[0]:g} to {fam[-1]:g} in {len(fam)} points); choose values that include "
                                f"it" if fam else f"the family '{spec['equilibrium']}' has no points"}
    return near[0], None


def check(spec, env, assume):
    p, why = _point(env, spec)
    if why is not None:
        return why
    if p.get("status") != "ok" or not p.get("eigenvalues"):
        return {"verdict": "undetermined", "measured": None,
                "detail": f"no solution at that point of '{spec['equilibrium']}' ({p.get('reason') or 'no eigenvalues'})"}
    tool = np.array([complex(*e) for e in p["eigenvalues"]])
    claimed = np.array(spec["equals"])
    tols = np.array([spec["tol"] if spec["tol"] is not None else 1e-8 * max(1.0, abs(c)) for c in claimed])
    where = f"of '{spec['equilibrium']}'" + (f" at {spec['at']:g}" if spec["at"] is not None else "") + (
        f" on the branch {spec['branch'].label}" if spec.get("branch") is not None else "")
    if len(claimed) > len(tool):
        return {"verdict": "refuted", "measured": None,
                "detail": f"{len(claimed)} eigenvalues claimed, but the tool's reduced linearization {where} has "
                          f"{len(tool)}: {_fmt(tool)}"}
    cost = np.abs(claimed[:, None] - tool[None, :])
    rows, cols = linear_sum_assignment(cost)
    err = cost[rows, cols]
    rest = [j for j in range(len(tool)) if j not in set(cols)]
    rest_tol = max(tols.max(initial=1e-8), 1e-8)
    stray = [tool[j] for j in rest if abs(tool[j]) > rest_tol]
    measured = float(err.max())
    ok = bool(np.all(err <= tols[rows])) and not stray
    detail = (f"the {len(claimed)} claimed eigenvalues {where} match the tool's to {measured:.3g} (largest "
              f"|claimed - tool|, tolerance {tols.max():g})")
    if rest:
        detail += (f"; {len(rest)} more tool eigenvalue(s) " + (f"are 0 to {max(abs(tool[j]) for j in rest):.1g} "
                                                                  f"(directions along the family or conserved "
                                                                  f"quantities)" if not stray else
                                                                  f"not claimed: {_fmt(stray)}"))
    rec = {"verdict": "confirmed" if ok else "refuted", "method": "numeric", "measured": measured,
           "tol": float(tols.max()), "detail": detail, "samples": len(claimed)}
    if not ok:
        worst = int(np.argmax(err - tols[rows]))
        rec["difference"] = (f"claimed {_fmt([claimed[rows[worst]]])}, tool {_fmt([tool[cols[worst]]])}"
                             if err[worst] > tols[rows[worst]] else f"unclaimed tool eigenvalues {_fmt(stray)}")
    return rec


def _fmt(values) -> str:
    return ", ".join(f"{z.real:.12g}" if abs(z.imag) < 1e-300 else f"{z.real:.12g}{z.imag:+.12g}i" for z in values)
