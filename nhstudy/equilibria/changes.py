"""Where the stability of a family changes, located between grid points.

Between two neighbouring solved points of the main branch, one spectrally stable and one unstable,
the eigenvalue that crosses the imaginary axis is the one with the largest real part on the
unstable side (the record's eigenvalues are matched along the family, so its index names one
curve). Its real part g(v) is a continuous function of the family value; the change is its root,
found by the Illinois variant of regula falsi (a bracket is always kept, convergence is
superlinear). At each trial value the equilibrium is solved again (from the bracket end nearest
to it) and its reduced spectrum matched to that end's, so the crossing eigenvalue is followed by
continuity even where another one (a zero of the family direction, say) is near.

Where the crossing eigenvalue's real part does not change sign (a reversible or conservative
system, where a real pair +-a collides at 0 and becomes +-i b: its real part falls to 0, to
roundoff, and stays there), the change is located by bisection on the stability verdict itself (unstable: max Re above
10 tol scale, the equilibria stage's rule). Near such a collision Re grows like the square root of
the distance to it, so the verdict's tolerance band is narrower than the bracket left at the end.

Each change is recorded with the family value, the bracket it was found in, the crossing
eigenvalue there and the state, and it is the value claims compare against (``change:``).
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment

from .eigen import reduced_linearization
from .solve import solve_point

__all__ = ["locate_changes", "XTOL", "MAX_ITERATIONS"]

XTOL = 1e-11            # bracket width, relative to 1 + |v|
ROUNDOFF = 1e-9         # a real part below this (relative to the Jacobian's scale) is 0 as computed
MAX_ITERATIONS = 80
STABLE, UNSTABLE = "spectrally_stable", "unstable"


def _spectrum(E, z, v):
    P = E.point(z, v)
    _, lam, _ = reduced_linearization(P, E.omega(z), E.system.n)
    return lam


def _follow(lam_ref, lam, zeros):
    """``lam`` reordered so that entry i is nearest the reference's entry i (least total distance);
    the entries ``zeros`` of the reference are zero along the whole bracket (a family direction) and
    take the values of ``lam`` nearest 0, so that an eigenvalue crossing 0 is never taken for one."""
    if len(lam_ref) != len(lam):
        return None
    out = np.empty_like(lam)
    by_size = list(np.argsort(np.abs(lam)))
    for i, j in zip(zeros, by_size):
        out[i] = lam[j]
    rest_ref = [i for i in range(len(lam)) if i not in zeros]
    rest = [j for j in range(len(lam)) if j not in by_size[:len(zeros)]]
    _, cols = linear_sum_assignment(np.abs(lam_ref[rest_ref][:, None] - lam[rest][None, :]))
    out[rest_ref] = lam[np.array(rest)[cols]]
    return out


def _align(la, lb, tiny):
    """(la, lb, zeros): the two ends' spectra with their family directions (|lambda| <= tiny at that
    end) first and the other eigenvalues of lb matched to la's (``_follow``). The records' own order
    follows each eigenvalue along the grid, which can pair a zero with an eigenvalue that is near 0
    at one end (the bicycle's capsize mode at 6 m/s, -0.004) and so hide its crossing."""
    za, zb = np.abs(la) <= tiny, np.abs(lb) <= tiny
    if len(la) != len(lb) or za.sum() != zb.sum():
        zeros = [i for i in range(len(la)) if za[i] and i < len(lb) and zb[i]]
        return la, lb, zeros
    zeros = list(range(int(za.sum())))
    la = np.concatenate((la[za], la[~za]))
    return la, _follow(la, lb, zeros), zeros


def locate_changes(E, spec, pts, records, state_of) -> list:
    """The stability changes along branch 0 of a family (a list of records, in family order).
    ``state_of(z)`` gives the record's state mapping of a solution vector z."""
    order = [i for i, r in enumerate(records) if r.get("branch") == 0 and r.get("family") is not None]
    order.sort(key=lambda i: records[i]["family"])
    out = []
    for a, b in zip(order, order[1:]):
        ra, rb = records[a], records[b]
        if ra.get("status") != "ok" or rb.get("status") != "ok":
            continue
        if {ra.get("stability"), rb.get("stability")} != {STABLE, UNSTABLE}:
            continue
        out.append(_locate(E, spec, pts[a], pts[b], ra, rb, state_of))
    return out


def _locate(E, spec, pa, pb, ra, rb, state_of):
    la = np.array([complex(*e) for e in ra["eigenvalues"]])
    lb = np.array([complex(*e) for e in rb["eigenvalues"]])
    # 0 as computed: below ROUNDOFF of the Jacobian's scale (a family direction; a real part that
    # falls to 0 and stays)
    roundoff = ROUNDOFF * max(1.0, float(ra.get("scale") or 1.0), float(rb.get("scale") or 1.0))
    la, lb, zeros = _align(la, lb, roundoff)
    unstable_side = la if ra["stability"] == UNSTABLE else lb
    k = int(np.argmax(np.where(np.isin(np.arange(len(la)), zeros), -np.inf, unstable_side.real)))
    # each end: [v, z, spectrum, g (the crossing real part), g as used by the Illinois step]
    ends = [[pa.v, pa.z, la, float(la[k].real)], [pb.v, pb.z, lb, float(lb[k].real)]]
    for e in ends:
        e.append(e[3])
    rec = {"between": [pa.v, pb.v], "from": ra["stability"], "to": rb["stability"], "branch": 0,
           "method": "regula falsi (Illinois) on the real part of the crossing eigenvalue"}
    stable_g = ends[0][3] if ra["stability"] == STABLE else ends[1][3]
    # a real part that sits at 0 on the stable side is 0 to roundoff, not to the stage's stability
    # tolerance: a genuine crossing whose stable end is merely close to the axis (the bicycle's
    # capsize mode at 6 m/s, -0.004) is followed to its root, not to where the verdict flips
    if not (ends[0][3] * ends[1][3] < 0 and stable_g < -roundoff):
        # the real part does not clearly change sign (it falls to 0 and stays: a reversible system)
        return _bisect_verdict(E, spec, pa, pb, ra, rb, rec, state_of)
    side = None
    iterations = 0
    for iterations in range(1, MAX_ITERATIONS + 1):
        (va, za, _, _, ga), (vb, zb, _, _, gb) = ends
        if abs(vb - va) <= XTOL * (1 + abs(va)):
            break
        v = (va * gb - vb * ga) / (gb - ga)
        if not min(va, vb) < v < max(va, vb):
            v = 0.5 * (va + vb)
        near = 0 if abs(v - va) <= abs(v - vb) else 1
        zn, lam_n = ends[near][1], ends[near][2]
        zs = za + (zb - za) * (v - va) / (vb - va)
        sol = solve_point(E, zs, v, spec.residual_tol)
        if not sol.ok:
            sol = solve_point(E, zn, v, spec.residual_tol)
        if not sol.ok:
            rec.update({"at": None, "status": "not_located",
                        "reason": f"no solution at the family value {v:.12g} inside the bracket ({sol.message})"})
            return rec
        lam = _follow(lam_n, _spectrum(E, sol.z, v), zeros)
        if lam is None:
            rec.update({"at": None, "status": "not_located",
                        "reason": f"the number of reduced eigenvalues changes at {v:.12g}"})
            return rec
        z, g = sol.z, float(lam[k].real)
        if g == 0.0:
            ends = [[v, z, lam, g, g], [v, z, lam, g, g]]
            break
        new = 0 if g * ends[0][3] > 0 else 1
        ends[new] = [v, z, lam, g, g]
        if new == side:                      # the same end moved twice: halve the other's value
            ends[1 - new][4] *= 0.5
        side = new
    best = min(ends, key=lambda e: abs(e[3]))
    v, z, lam, g = best[:4]
    va, vb = ends[0][0], ends[1][0]
    rec.update({"at": float(v), "status": "ok", "width": float(abs(vb - va)), "iterations": iterations,
                "eigenvalue": [float(lam[k].real), float(lam[k].imag)], "state": state_of(z),
                "omega": {name: float(w) for name, w in zip(E.system.generator_names, E.omega(z))}
                if spec.relative else {}})
    return rec


def _unstable(E, spec, z, v):
    """(solution vector, spectrum, is it unstable by the equilibria stage's rule) at v near z."""
    sol = solve_point(E, z, v, spec.residual_tol)
    if not sol.ok:
        return None, None, None
    P = E.point(sol.z, v)
    _, lam, diag = reduced_linearization(P, E.omega(sol.z), E.system.n)
    scale = max(1.0, diag["jacobian_norm"])
    return sol.z, lam, bool(lam.size and float(np.max(lam.real)) > 10 * spec.tolerance * scale)


def _bisect_verdict(E, spec, pa, pb, ra, rb, rec, state_of):
    lo, hi = [pa.v, pa.z, ra["stability"] == UNSTABLE, None], [pb.v, pb.z, rb["stability"] == UNSTABLE, None]
    iterations = 0
    for iterations in range(1, MAX_ITERATIONS + 1):
        if abs(hi[0] - lo[0]) <= XTOL * (1 + abs(lo[0])):
            break
        v = 0.5 * (lo[0] + hi[0])
        z, lam, unstable = _unstable(E, spec, lo[1] + 0.5 * (hi[1] - lo[1]), v)
        if z is None:
            rec.update({"at": None, "status": "not_located",
                        "reason": f"no solution at the family value {v:.12g} inside the bracket"})
            return rec
        if unstable == lo[2]:
            lo = [v, z, unstable, lam]
        else:
            hi = [v, z, unstable, lam]
    stable_end = lo if not lo[2] else hi
    v, z = stable_end[0], stable_end[1]
    lam = stable_end[3] if stable_end[3] is not None else _spectrum(E, z, v)
    k = int(np.argmax(np.abs(lam.imag))) if lam.size else 0
    rec.update({"at": float(v), "status": "ok", "width": float(abs(hi[0] - lo[0])), "iterations": iterations,
                "method": "bisection on the stability verdict (the crossing eigenvalue's real part only reaches 0)",
                "eigenvalue": [float(lam[k].real), float(lam[k].imag)] if lam.size else None,
                "state": state_of(z),
                "omega": {name: float(w) for name, w in zip(E.system.generator_names, E.omega(z))}
                if spec.relative else {}})
    return rec
