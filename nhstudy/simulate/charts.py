"""Watch a motion's distance from the coordinate singularities of its equations' rotation angles.

A frame oriented by three angles (``sequence: ZXY``) has a chart singularity, gimbal lock, where the
determinant c of d(w)/d(angle rates) is 0 (``Equations.charts``: cos(theta) for ZXY). On a motion
that passes near it the rates of the outer angles grow as 1/|c| and the mass matrix's condition
number as 1/c^2, so an adaptive step collapses there. The watch follows min |c| along the accepted
steps and stops the run, by name, once |c| < CHART_LIMIT: the angles no longer describe the motion
to the accuracy the study asks for (the remedy is a frame without that singularity:
``quaternion: [q0, q1, q2, q3]``). The closest approach is recorded either way.
"""
from __future__ import annotations

import numpy as np

__all__ = ["CHART_LIMIT", "NEAR", "ChartWatch"]

# |c| below which a run stops: the outer angles' rates exceed 1e4 times the angular velocity and
# cond(M) ~ 1/c^2 passes 1e8 (half of double precision's digits are gone from the accelerations)
CHART_LIMIT = 1.0e-4
NEAR = 1.0e-2          # a run that fails for another reason this close to one names it too

STOP_REASON = "coordinate_singularity"


class ChartWatch:
    """The charts of ``problem.equations`` (a NumericProblem), evaluated along one motion."""

    def __init__(self, problem):
        charts = list(getattr(problem.equations, "charts", {}).items())
        self.labels = [label for label, _ in charts]
        self.exprs = [expr for _, expr in charts]
        self._f = problem.evaluate(self.exprs) if charts else None
        self.closest = None            # (|c|, index, t)

    def __bool__(self):
        return bool(self.labels)

    def values(self, t, x):
        """|c| for each chart singularity c, in the order of ``labels``."""
        return np.abs(np.atleast_1d(np.asarray(self._f(t, x), dtype=float)))

    def update(self, t, x) -> str | None:
        """Follow the state after an accepted step; a message naming the singularity once it is
        closer than CHART_LIMIT, else None."""
        if not self.labels:
            return None
        v = self.values(t, x)
        i = int(np.argmin(v))
        if not np.isfinite(v[i]):
            return None
        if self.closest is None or v[i] < self.closest[0]:
            self.closest = (float(v[i]), i, float(t))
        return self._stop_message(t, v[i], i)

    def update_steps(self, T, X):
        """:meth:`update` over consecutive accepted steps (rows of X at times T) in one evaluation:
        (i, message) of the first step it stops at, or None; the closest approach is followed up to
        that step."""
        if not self.labels:
            return None
        V = np.abs(np.asarray(self._f(T, X), dtype=float).reshape(len(T), -1))
        idx = np.argmin(V, axis=1)                  # a NaN is its row's argmin: that row is skipped
        v = V[np.arange(len(T)), idx]
        finite = np.isfinite(v)
        below = np.flatnonzero(finite & (v < CHART_LIMIT))
        end = int(below[0]) + 1 if below.size else len(T)
        rows = np.flatnonzero(finite[:end])
        if rows.size:
            j = rows[np.argmin(v[rows])]           # the first of the smallest, as step by step
            if self.closest is None or v[j] < self.closest[0]:
                self.closest = (float(v[j]), int(idx[j]), float(T[j]))
        if below.size:
            i = end - 1
            return i, self._stop_message(T[i], v[i], int(idx[i]))
        return None

    def _stop_message(self, t, value, i):
        if value < CHART_LIMIT:
            return (f"approached the coordinate singularity of {self.labels[i]}: |{self._text(i)}| = {value:.3g} at "
                    f"t = {t:.6g} (it is 0 there and the angles stop describing the orientation; the angle rates grow "
                    f"as 1/|{self._text(i)}| and the run stops below {CHART_LIMIT:g}); orient the frame by a "
                    f"quaternion: [q0, q1, q2, q3] for a motion through it")
        return None

    def at_start(self, t, x) -> str | None:
        """Why a motion cannot start at ``x``: it is within CHART_LIMIT of a singularity, or None."""
        if not self.labels:
            return None
        v = self.values(t, x)
        i = int(np.argmin(v))
        if not v[i] < CHART_LIMIT:
            return None
        return (f"the initial state is at the coordinate singularity of {self.labels[i]}: |{self._text(i)}| = "
                f"{v[i]:.3g} (below {CHART_LIMIT:g}, where the angle rates do not determine the angular velocity); "
                f"expected a state away from it, or the frame oriented by a quaternion: [q0, q1, q2, q3]")

    def hint(self) -> str | None:
        """For a run that failed otherwise: the singularity it had come near, if it had."""
        if self.closest is None or self.closest[0] >= NEAR:
            return None
        value, i, t = self.closest
        return (f"it had come near the coordinate singularity of {self.labels[i]} (|{self._text(i)}| = {value:.3g} "
                f"at t = {t:.6g})")

    def record(self) -> dict | None:
        """The closest approach, for the results: chart, expression, |value| and time."""
        if self.closest is None:
            return None
        value, i, t = self.closest
        return {"chart": self.labels[i], "expression": self._text(i), "closest": value, "t": t,
                "limit": CHART_LIMIT}

    def _text(self, i):
        from ..input.expr import to_text
        return to_text(self.exprs[i])
