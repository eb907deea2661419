"""Continuation of a one-parameter family F(z, v) = 0 over a grid of values v.

From the start value the family is followed towards both ends of the grid. Each next grid value
is predicted by the secant through the two previous points and corrected at fixed v. When the
correction fails (no convergence, or a jump away from the branch: the step disagrees with the
tangent), the branch is followed by pseudo-arclength in w = (z, v): the tangent is the null
vector of [dF/dz, dF/dv], and the corrector adds tangent . (w - w_prev) = ds. Along the arc:

* v reaches the grid value: correct there and go on with the secant;
* v turns back (the tangent's v-component changes sign): a fold. Its location is refined by
  bisection on that sign; the grid values past it have no solution on this branch, and the
  branch that turns back is followed while it crosses grid values (recorded as ``branch: 1``);
* the arc cannot be continued even with small steps: the family ends there (bisection between
  the last point and the first failure gives the end to a stated tolerance).

Every grid value gets an entry: a solution, or ``no_solution`` with the reason.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .solve import solve_point

__all__ = ["FamilyPoint", "FamilyEnd", "follow_family", "tangent", "MAX_START_TRIES"]


@dataclass
class FamilyPoint:
    v: float
    z: np.ndarray | None
    residual: float
    ok: bool
    branch: int = 0
    reason: str = ""


@dataclass
class FamilyEnd:
    at: float
    kind: str            # "fold" | "no_solution" | "range"
    side: str            # "from" | "to"
    reason: str
    z: np.ndarray | None = None
    extra: dict = field(default_factory=dict)


def tangent(eqs, z, v, previous=None):
    """Unit null vector of [dF/dz, dF/dv] at (z, v), oriented like ``previous`` (or with dv > 0)."""
    F, J, Jv = eqs.residual_and_jacobian(z, v)
    full = np.hstack([J, Jv[:, None]])
    _, sv, vt = np.linalg.svd(full)
    t = vt[-1]
    if previous is not None:
        if t @ previous < 0:
            t = -t
    elif t[-1] < 0:
        t = -t
    return t


MAX_START_TRIES = 12


def follow_family(eqs, values, start_index: int, z0, residual_tol: float, log=lambda m: None):
    """(points: one per grid value, plus points of a returning branch; ends found; notes).

    When the guess does not converge at the start value, up to MAX_START_TRIES other grid values
    (nearest first, then spread over the grid) are tried with the same guess; the notes say so."""
    values = [float(v) for v in values]
    points: dict = {}
    extra_points = []
    ends, notes = [], []
    first = solve_point(eqs, z0, values[start_index], residual_tol)
    if not first.ok:
        requested = start_index
        order = sorted(range(len(values)), key=lambda i: abs(i - requested))[1:]
        step = max(1, len(order) // MAX_START_TRIES)
        tries = (order[:MAX_START_TRIES // 2] + order[MAX_START_TRIES // 2::step])[:MAX_START_TRIES]
        for i in tries:
            sol = solve_point(eqs, z0, values[i], residual_tol)
            if sol.ok:
                notes.append(f"no solution near the guess at the start value {values[requested]:.6g} "
                             f"({first.message}); the family was started at {values[i]:.6g} instead")
                first, start_index = sol, i
                break
    if not first.ok:
        reason = (f"no solution near the guess at {values[start_index]:.6g} ({first.message}) nor at "
                  f"{min(MAX_START_TRIES, len(values) - 1)} other values; give a closer guess or another start value")
        pts = [FamilyPoint(v, None, float("nan"), False, 0, reason) for v in values]
        return pts, [FamilyEnd(values[start_index], "no_solution", "from", reason)], notes
    points[start_index] = FamilyPoint(values[start_index], first.z, first.residual, True)
    for direction, side in ((1, "to"), (-1, "from")):
        idx = list(range(start_index + direction, len(values) if direction > 0 else -1, direction))
        end, more = _sweep(eqs, values, idx, points, start_index, residual_tol, side, log)
        extra_points.extend(more)
        if end is not None:
            ends.append(end)
    out = [points.get(i) or FamilyPoint(v, None, float("nan"), False, 0, "not reached") for i, v in enumerate(values)]
    return out + extra_points, ends, notes


def _sweep(eqs, values, idx, points, start_index, tol, side, log):
    history = [(values[start_index], points[start_index].z)]
    prev_t = tangent(eqs, points[start_index].z, values[start_index])
    if idx and prev_t[-1] * (values[idx[0]] - values[start_index]) < 0:   # point the way of the sweep
        prev_t = -prev_t
    for pos, i in enumerate(idx):
        v = values[i]
        v_last, z_last = history[-1]
        if len(history) >= 2:
            (v_a, z_a), (v_b, z_b) = history[-2], history[-1]
            pred = z_b + (z_b - z_a) * (v - v_b) / (v_b - v_a)
        else:
            pred = z_last + prev_t[:-1] / prev_t[-1] * (v - v_last) if abs(prev_t[-1]) > 1e-12 else z_last
        sol = solve_point(eqs, pred, v, tol)
        if sol.ok and _on_branch(z_last, v_last, sol.z, v, prev_t):
            points[i] = FamilyPoint(v, sol.z, sol.residual, True)
            history.append((v, sol.z))
            prev_t = tangent(eqs, sol.z, v, prev_t)
            continue
        # natural continuation failed: follow the arc from the last point
        outcome = _arc_to(eqs, z_last, v_last, v, prev_t, tol)
        if outcome[0] == "reached":
            _, z_new, t_new = outcome
            points[i] = FamilyPoint(v, z_new, _res(eqs, z_new, v), True)
            history.append((v, z_new))
            prev_t = t_new
            continue
        rest = idx[pos:]
        if outcome[0] == "fold":
            _, v_fold, z_fold, w_arc, t_arc = outcome
            extra = _describe_turn(eqs, z_fold, v_fold)
            reason = (f"fold at {v_fold:.6g}: the branch turns back there (two branches meet){extra}; "
                      f"beyond it no solution on this family")
            for j in rest:
                points[j] = FamilyPoint(values[j], None, float("nan"), False, 0, reason + _evidence(eqs, z_fold,
                                                                                                   values[j], tol))
            returning = _returning_branch(eqs, values, w_arc, t_arc, tol)
            return FamilyEnd(v_fold, "fold", side, reason, z_fold), returning
        _, v_end, z_end, why = outcome
        reason = f"the family ends near {v_end:.6g}: {why}"
        for j in rest:
            points[j] = FamilyPoint(values[j], None, float("nan"), False, 0, reason)
        return FamilyEnd(v_end, "no_solution", side, reason, z_end), []
    v_edge = values[idx[-1]] if idx else values[start_index]
    return FamilyEnd(v_edge, "range", side, f"the family continues to the end of the requested range "
                                                f"({v_edge:.6g})"), []


def _evidence(eqs, z, v, tol):
    """The least-squares attempt from the fold point at a value past it, as evidence for the reason."""
    sol = solve_point(eqs, z, v, tol)
    if sol.ok:
        return (f" (a solution with residual {sol.residual:.2g} exists here on another branch, not connected "
                f"to this family through the fold)")
    return f" (least-squares residual from the fold point: {sol.residual:.3g})"


def _res(eqs, z, v):
    return float(np.max(np.abs(eqs.residual_and_jacobian(z, v)[0])))


def _on_branch(z0, v0, z1, v1, t, cos_min=0.8):
    step = np.append(z1 - z0, v1 - v0)
    norm = np.linalg.norm(step)
    return norm == 0 or abs(step @ t) / norm >= cos_min


def _arc_to(eqs, z, v, target, t, tol, max_steps=400):
    """Follow the arc from (z, v) along tangent t until v passes ``target``, v turns back, or it fails."""
    w = np.append(z, v)
    forward = np.sign(target - v)            # the way v has to go; a fold is where the tangent turns
    ds = max(abs(target - v), 1e-12) / max(abs(t[-1]), 0.2) * 0.5
    ds_min = ds * 1e-6
    for _ in range(max_steps):
        sol = solve_point(eqs, w + ds * t, None, tol, arc=(w, t, ds))
        w_new = np.append(sol.z, sol.v) if sol.ok else None
        if w_new is None or (w_new - w) @ t <= 0:
            ds *= 0.5
            if ds < ds_min:
                return _end_by_bisection(eqs, z, v, w, target, tol)
            continue
        t_new = tangent(eqs, w_new[:-1], w_new[-1], t)
        if (w_new[-1] - target) * (w[-1] - target) <= 0 or w_new[-1] == target:   # crossed the target
            fixed = solve_point(eqs, _interp(w, w_new, target), target, tol)
            if fixed.ok:
                return "reached", fixed.z, tangent(eqs, fixed.z, target, t)
        if t_new[-1] * forward < 0 <= t[-1] * forward or (t_new[-1] * forward < 0 and (w_new[-1] - w[-1]) * forward < 0):
            v_fold, z_fold, w_on, t_on = _locate_fold(eqs, w, t, w_new, t_new, ds, tol, forward)
            return "fold", v_fold, z_fold, w_on, t_on
        w, t = w_new, t_new
        # the step is capped so as not to overshoot the target by much: measured along the arc, which
        # near a fold moves in v only at the rate |t_v| (a cap of the distance in v alone left the arc
        # crawling towards a fold just short of the target until it gave up)
        ds = min(ds * 1.5, 4 * abs(target - w[-1]) / max(abs(t[-1]), 1e-3) + ds_min)
    return _end_by_bisection(eqs, z, v, w, target, tol)


def _interp(w0, w1, target):
    s = (target - w0[-1]) / (w1[-1] - w0[-1])
    return (w0 + s * (w1 - w0))[:-1]


def _locate_fold(eqs, w_a, t_a, w_b, t_b, ds, tol, forward, rounds=40):
    """Bisection on the sign of the tangent's v-component (relative to ``forward``) between two arc points."""
    lo, hi = 0.0, ds
    best = (w_b, t_b)
    for _ in range(rounds):
        mid = 0.5 * (lo + hi)
        sol = solve_point(eqs, w_a + mid * t_a, None, tol, arc=(w_a, t_a, mid))
        if not sol.ok:
            break
        w_m = np.append(sol.z, sol.v)
        t_m = tangent(eqs, w_m[:-1], w_m[-1], t_a)
        if t_m[-1] * forward >= 0:
            lo = mid
        else:
            hi = mid
            best = (w_m, t_m)
        if hi - lo < 1e-13 * max(1.0, ds):
            break
    sol = solve_point(eqs, w_a + lo * t_a, None, tol, arc=(w_a, t_a, lo)) if lo > 0 else None
    w_f = np.append(sol.z, sol.v) if sol is not None and sol.ok else w_a
    return float(w_f[-1]), w_f[:-1], best[0], best[1]


def _end_by_bisection(eqs, z, v, w_stuck, target, tol, rounds=40):
    """The last value between v (solved) and target (not) where the family still has a solution."""
    lo, hi, z_lo = v, target, z
    for _ in range(rounds):
        mid = 0.5 * (lo + hi)
        sol = solve_point(eqs, z_lo, mid, tol)
        if sol.ok and _on_branch(z_lo, lo, sol.z, mid, np.append(np.zeros_like(z), 1.0), cos_min=0.0):
            lo, z_lo = mid, sol.z
        else:
            hi = mid
        if abs(hi - lo) <= 1e-9 * max(1.0, abs(lo)):
            break
    last = solve_point(eqs, z_lo, hi, tol)
    why = f"past it {last.message or 'the branch is lost'}: no solution of the equations there"
    return "end", float(lo), z_lo, why


def _describe_turn(eqs, z, v):
    """What the family point at a fold looks like, for the reason text."""
    x = eqs.state(z)
    n = eqs.system.n
    speed = float(np.linalg.norm(x[n:])) if eqs.relative else 0.0
    omega = eqs.omega(z)
    if eqs.relative and speed < 1e-4 and float(np.max(np.abs(omega), initial=0.0)) < 1e-4:
        return f" — the velocities vanish there (|u| = {speed:.2g}): the family meets a plain equilibrium"
    return ""


def _returning_branch(eqs, values, w, t, tol, max_steps=2000):
    """Follow the branch past a fold (v now moving back) and keep a point at each grid value crossed."""
    out = []
    grid = sorted(values)
    lo, hi = grid[0], grid[-1]
    span = hi - lo
    h = span / max(len(values) - 1, 1)
    ds = h * 0.5
    for _ in range(max_steps):
        sol = solve_point(eqs, w + ds * t, None, tol, arc=(w, t, ds))
        if not sol.ok:
            ds *= 0.5
            if ds < span * 1e-8:
                break
            continue
        w_new = np.append(sol.z, sol.v)
        # the grid values this step crossed, in the order the branch passes them (records of a
        # branch are in arc order, which eigenvalue matching and the figures follow)
        crossed = sorted((g for g in grid if (g - w[-1]) * (g - w_new[-1]) < 0),
                         key=lambda g: (g - w[-1]) * np.sign(w_new[-1] - w[-1]))
        for g in crossed:
            fixed = solve_point(eqs, _interp(w, w_new, g), g, tol)
            if fixed.ok:
                out.append(FamilyPoint(g, fixed.z, fixed.residual, True, 1))
        t = tangent(eqs, w_new[:-1], w_new[-1], t)
        w = w_new
        if not (lo - 1e-12 <= w[-1] <= hi + 1e-12):
            break
        if np.sign(t[-1]) == 0:
            break
        ds = min(ds * 1.5, h / max(abs(t[-1]), 1e-2))
    return out
