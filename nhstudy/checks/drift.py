"""Measured figures and pass/fail checks: energy balance, constraint drift, formulation agreement.

    energy_drift      max_t |E(t) - E(0) - W(t)| / max(1, |E(0)|), W the work of the
                      non-conservative forces, integrated with the motion (W' = Q . u)
    constraint_drift  max position residual |phi(q, t)| and velocity residual |A u + b|
    formulation_agreement
                      max |F_k(x) - F_lagrange(x)| / max(1, |F_lagrange(x)|) over random admissible
                      states x (seeded), F_k the vector field of formulation k

For natural systems whose energy or constraints depend explicitly on time, or whose constraints are
affine, W also integrates -dL/dt|explicit and the work -lambda.b of the constraint forces, so the
balance still closes (see nhstudy.simulate.system.energy_balance_terms). Where no such balance
exists (T with terms linear in u together with time dependence), the figure is reported as
measured and the check is marked not applicable instead of a false pass.
"""
from __future__ import annotations

import numpy as np

from ..numeric import SingularSystemError
from ..simulate.system import energy_balance_terms

__all__ = ["energy_series", "energy_drift", "constraint_series", "constraint_drift", "explicit_time", "balance_note",
           "formulation_agreement", "check_record", "multipliers_along", "energy_growth"]


def explicit_time(equations):
    """None if E(t) - E(0) - W(t) = 0 is a valid balance for this system (W as integrated by the
    simulation, see :func:`nhstudy.simulate.system.energy_balance_terms`); otherwise why not."""
    return energy_balance_terms(equations)[2]


def balance_note(equations):
    """What W contains beyond the work of the forces, in words (None if nothing)."""
    extra, affine, reason = energy_balance_terms(equations)
    if reason:
        return None
    parts = []
    if extra is not None:
        parts.append("the explicit time dependence of the Lagrangian (-dL/dt at fixed q, u)")
    if affine:
        parts.append("the work of the affine constraint forces (-lambda.b)")
    return ("W includes " + " and ".join(parts)) if parts else None


def energy_series(problem, t, X):
    if len(t) == 0:
        return np.zeros(0)
    return problem.energy_many(np.asarray(t, dtype=float), X)


def _step_drift(result, key):
    sd = getattr(result, "extra", None) or {}
    sd = sd.get("step_drift")
    return None if not sd else sd.get(key)


def energy_drift(problem, result):
    """(figure, E, series): the energy balance error at each sample, and the figure: its maximum
    over the samples and, where the driver measured it (``result.extra["step_drift"]``), over
    every accepted step (nhstudy.simulate.stepdrift)."""
    E = energy_series(problem, result.t, result.X)
    err = E - E[0] - result.W
    scale = max(1.0, abs(E[0]))
    series = np.abs(err) / scale
    figure = float(np.max(series)) if len(series) else 0.0
    at_steps = _step_drift(result, "energy")
    if at_steps is not None:
        figure = float(np.max([figure, at_steps]))        # NaN wins, as at samples
    return figure, E, series


def constraint_series(problem, t, X):
    """(position residuals: samples x holonomic, velocity residuals: samples x m)."""
    pos = np.array([problem.position_residuals(ti, xi) for ti, xi in zip(t, X)]) if problem.holonomic_names \
        else np.zeros((len(t), 0))
    vel = np.array([problem.velocity_residuals(ti, xi) for ti, xi in zip(t, X)]) if problem.m \
        else np.zeros((len(t), 0))
    return pos.reshape(len(t), -1), vel.reshape(len(t), -1)


def constraint_drift(problem, result):
    """({position, velocity, max}, pos, vel): residuals at each sample; the figures are maxima over
    the samples and, where the driver measured them, over every accepted step."""
    pos, vel = constraint_series(problem, result.t, result.X)
    p = float(np.max(np.abs(pos))) if pos.size else 0.0
    v = float(np.max(np.abs(vel))) if vel.size else 0.0
    sp_, sv = _step_drift(result, "position"), _step_drift(result, "velocity")
    if sp_ is not None and pos.size:
        p = float(np.max([p, sp_]))
    if sv is not None and vel.size:
        v = float(np.max([v, sv]))
    return {"position": p, "velocity": v, "max": float(np.max([p, v]))}, pos, vel


def formulation_agreement(problems: dict, states, t=0.0):
    """{formulation: max relative disagreement with lagrange_dalembert}; problems share the state."""
    ref = problems["lagrange_dalembert"]
    refs = [ref.rhs(t, x) for x in states] if len(problems) > 1 else []
    out = {}
    for name, p in problems.items():
        if name == "lagrange_dalembert":
            out[name] = 0.0
            continue
        worst = 0.0
        for x, a in zip(states, refs):
            b = p.rhs(t, x)
            worst = max(worst, float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(a))))))
        out[name] = worst
    return out


def check_record(name, measured, limit, applicable=True, note=None):
    rec = {"name": name, "measured": None if measured is None else float(measured), "limit": float(limit)}
    if not applicable or measured is None or not np.isfinite(measured):
        rec["passed"] = None if not applicable else False
        rec["status"] = "not_applicable" if not applicable else "failed"
    else:
        rec["passed"] = bool(measured <= limit)
        rec["status"] = "passed" if rec["passed"] else "failed"
    if note:
        rec["detail"] = note
    return rec


def multipliers_along(problem, result):
    """The multipliers at every sample of a simulation result (NaN where the system is singular)."""
    out = []
    for t, x in zip(result.t, result.X):
        try:
            out.append(problem.multipliers(t, x))
        except (SingularSystemError, np.linalg.LinAlgError, ValueError):
            out.append(np.full(problem.m, np.nan))
    return np.array(out).reshape(len(result.t), problem.m)


def energy_growth(t, err):
    """max energy error over the last 90 % of the run divided by that over the first 10 %."""
    if len(t) < 20:
        return None
    cut = t[0] + 0.1 * (t[-1] - t[0])
    early = float(np.max(err[t <= cut]))
    late = float(np.max(err[t > cut]))
    return late / early if early > 0 else None
