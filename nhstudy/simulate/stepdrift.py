"""Energy and constraint drift at every accepted step, not only at the output samples.

A solver's steps are where it actually computed the motion; samples between them come from its
dense output. A drift peak between two samples (few samples, an energy error that oscillates) is
missed by the samples but not by the steps. The driver calls :meth:`StepDrift.update` with the
state after each accepted step (after a projection, when the simulation projects: the state the
integration continues from); the figures are the same as nhstudy.checks computes at samples:

    energy     |E(t) - E(0) - W(t)| / max(1, |E(0)|)
    position   max |phi(q, t)| over the kept holonomic constraints
    velocity   max |A u + b| over the constraint rows

``StepDrift`` follows several motions at once (an ensemble: one row per member), with one
compiled call per figure and step.
"""
from __future__ import annotations

import numpy as np

__all__ = ["StepDrift", "drift_where"]


class StepDrift:
    def __init__(self, problem, t0, X0):
        X0 = np.atleast_2d(np.asarray(X0, dtype=float))
        self.problem = problem
        self.E0 = problem.energy_many(t0, X0)
        self.scale = np.maximum(1.0, np.abs(self.E0))
        k = X0.shape[0]
        self.energy = np.zeros(k)
        self.position = np.zeros(k)
        self.velocity = np.zeros(k)
        self.steps = np.zeros(k, dtype=int)
        self._hol = bool(problem.holonomic_names)
        self._m = problem.m

    def update(self, t, Y, rows=None):
        """Y: the states (q, u, W) after an accepted step, one row per member in ``rows`` (default
        all). Non-finite figures are kept (NaN makes the maximum NaN, as at samples)."""
        Y = np.atleast_2d(np.asarray(Y, dtype=float))
        rows = np.arange(Y.shape[0]) if rows is None else np.asarray(rows, dtype=int)
        X, W = Y[:, :-1], Y[:, -1]
        p = self.problem
        with np.errstate(all="ignore"):
            err = np.abs(p.energy_many(t, X) - self.E0[rows] - W) / self.scale[rows]
            self.energy[rows] = _max(self.energy[rows], err)
            if self._hol:
                pos = np.abs(np.asarray(p.position_residuals(t, X), dtype=float).reshape(len(rows), -1))
                self.position[rows] = _max(self.position[rows], pos.max(axis=1))
            if self._m:
                vel = np.abs(np.asarray(p.velocity_residuals(t, X), dtype=float).reshape(len(rows), -1))
                self.velocity[rows] = _max(self.velocity[rows], vel.max(axis=1))
        self.steps[rows] += 1

    def record(self, j=0) -> dict:
        return {"steps": int(self.steps[j]), "energy": float(self.energy[j]), "position": float(self.position[j]),
                "velocity": float(self.velocity[j])}


def _max(a, b):
    """Elementwise maximum that keeps NaN (np.maximum does)."""
    return np.maximum(a, b)


def drift_where(result) -> str:
    """What the drift figures of a simulation were measured over, for results.json."""
    sd = result.extra.get("step_drift") if getattr(result, "extra", None) else None
    samples = len(result.t)
    if not sd:
        return f"every sample ({samples} samples)"
    return f"every accepted step ({sd['steps']} steps) and every sample ({samples} samples)"
