"""Energy and constraint drift at every accepted step, not only at the output samples.

A solver's steps are where it actually computed the motion; samples between them come from its
dense output. A drift peak between two samples (few samples, an energy error that oscillates) is
missed by the samples but not by the steps. The driver calls :meth:`StepDrift.update` with the
state after each accepted step (after a projection, when the simulation projects: the state the
integration continues from); the figures are the same as nhstudy.checks.drift computes at samples:

    energy     |E(t) - E(0) - W(t)| / max(1, |E(0)|)
    position   max |phi(q, t)| over the kept holonomic constraints
    velocity   max |A u + b| over the constraint rows

``StepDrift`` follows several motions at once (an ensemble: one row per member), with one
compiled call per figure and step.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

__all__ = ["StepDrift", "drift_where"]


class StepDrift:
    def __init__(self, problem, t0, X0):
        X0 = np.atleast_2d(np.asarray(X0, dtype=float))
        self.problem = problem
        eq = problem.equations
        self._nh = len(problem.holonomic_names)
        self._m = problem.m
        exprs = [eq.energy] + list(eq.holonomic.values())
        if self._m:
            exprs += list(eq.constraint_matrix * sp.Matrix(eq.u) + eq.constraint_affine)
        # the energy, phi and A u + b in one compiled call per step, for all rows at once (compiled
        # once per problem; problems from with_parameters share it, the parameters being inputs)
        self._c = problem._get("stepdrift", lambda: problem._compile(exprs))
        n = problem.n
        self._buf = np.empty(1 + 2 * n + len(problem._pvals))
        self._buf[1 + 2 * n:] = problem._pvals
        self._out = np.empty((1, self._c.size))
        self._n2 = 2 * n
        self.E0 = self._values(t0, X0)[:, 0].copy()
        self.scale = np.maximum(1.0, np.abs(self.E0))
        self._e0, self._s0 = float(self.E0[0]), float(self.scale[0])
        k = X0.shape[0]
        self.energy = np.zeros(k)
        self.position = np.zeros(k)
        self.velocity = np.zeros(k)
        self.steps = np.zeros(k, dtype=int)

    def _values(self, t, X):
        if X.shape[0] == 1:                       # a single run: no array building per step
            buf = self._buf
            buf[0] = t
            buf[1:1 + self._n2] = X[0]
            return self._c.into(buf, self._out[0]).reshape(1, -1)
        return np.asarray(self._c(self.problem._point(t, X)), dtype=float).reshape(X.shape[0], -1)

    def update(self, t, Y, rows=None):
        """Y: the states (q, u, W) after an accepted step, one row per member in ``rows`` (default
        all). Non-finite figures are kept (NaN makes the maximum NaN, as at samples)."""
        Y = np.asarray(Y, dtype=float)
        if rows is None and Y.shape[0] == 1 and len(self.energy) == 1:
            self._update_one(t, Y[0])
            return
        rows = slice(None) if rows is None else np.asarray(rows, dtype=int)
        with np.errstate(all="ignore"):
            out = self._values(t, Y[:, :-1])
            err = np.abs(out[:, 0] - self.E0[rows] - Y[:, -1]) / self.scale[rows]
            self.energy[rows] = np.maximum(self.energy[rows], err)
            nh = self._nh
            if nh:
                self.position[rows] = np.maximum(self.position[rows], np.abs(out[:, 1:1 + nh]).max(axis=1))
            if self._m:
                self.velocity[rows] = np.maximum(self.velocity[rows], np.abs(out[:, 1 + nh:]).max(axis=1))
        self.steps[rows] += 1

    def update_steps(self, T, Y):
        """:meth:`update` of a single run over consecutive accepted steps (rows of Y at times T) in
        one evaluation: the same maxima (a NaN kept) and step count."""
        T, Y = np.asarray(T, dtype=float), np.asarray(Y, dtype=float)
        if len(T) == 1:
            self._update_one(float(T[0]), Y[0])
            return
        with np.errstate(all="ignore"):
            out = self._values(T, Y[:, :-1])
            self.energy[0] = np.maximum(self.energy[0], (np.abs(out[:, 0] - self._e0 - Y[:, -1]) / self._s0).max())
            nh = self._nh
            if nh:
                self.position[0] = np.maximum(self.position[0], np.abs(out[:, 1:1 + nh]).max())
            if self._m:
                self.velocity[0] = np.maximum(self.velocity[0], np.abs(out[:, 1 + nh:]).max())
        self.steps[0] += len(T)

    def _update_one(self, t, y):
        """The same for one run, in Python floats (a few microseconds a step)."""
        buf = self._buf
        buf[0] = t
        buf[1:1 + self._n2] = y[:-1]
        out = self._c.into(buf, self._out[0])
        e = abs(out[0] - self._e0 - y[-1]) / self._s0
        if not e <= self.energy[0] and self.energy[0] == self.energy[0]:    # larger, or NaN (then kept)
            self.energy[0] = e
        if len(out) > 1:
            a = np.abs(out)
            nh = self._nh
            if nh:
                p = a[1:1 + nh].max()
                if not p <= self.position[0] and self.position[0] == self.position[0]:
                    self.position[0] = p
            if self._m:
                v = a[1 + nh:].max()
                if not v <= self.velocity[0] and self.velocity[0] == self.velocity[0]:
                    self.velocity[0] = v
        self.steps[0] += 1

    def record(self, j=0) -> dict:
        return {"steps": int(self.steps[j]), "energy": float(self.energy[j]), "position": float(self.position[j]),
                "velocity": float(self.velocity[j])}


def drift_where(result) -> str:
    """What the drift figures of a simulation were measured over, for results.json."""
    sd = result.extra.get("step_drift") if getattr(result, "extra", None) else None
    samples = len(result.t)
    if not sd:
        return f"every sample ({samples} samples)"
    return f"every accepted step ({sd['steps']} steps) and every sample ({samples} samples)"
