"""Every scipy ``solve_ivp`` method as a registered :class:`Solver` (one wrapper, one name each)."""
from __future__ import annotations

import numpy as np
from scipy import integrate

from .base import Solver, register_solver

__all__ = ["ScipySolver", "SCIPY_METHODS"]

SCIPY_METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
_IMPLICIT = ("Radau", "BDF", "LSODA")


class ScipySolver(Solver):
    """Steps scipy's own OdeSolver; its dense output gives the samples between steps."""
    scipy_name = None

    def __init__(self, system, t0, y0, t_bound, rtol=1e-9, atol=1e-11, max_step=None, first_step=None, **options):
        super().__init__(system, t0, y0, t_bound, **options)
        cls = getattr(integrate, self.scipy_name)
        kw = {"rtol": rtol, "atol": atol, "max_step": np.inf if max_step is None else max_step}
        if first_step is not None and 0 < first_step <= t_bound - t0:
            kw["first_step"] = first_step          # a restart goes on at the step size reached
        if self.scipy_name in _IMPLICIT and system.stabilize != "baumgarte":
            kw["jac"] = system.jac
        self._s = cls(system.F, t0, self.y, t_bound, **kw)

    def _step_impl(self):
        msg = self._s.step()
        if self._s.status == "failed":
            return f"{self.scipy_name} stopped at t = {self._s.t:.6g}: {msg}"
        self.t, self.y = float(self._s.t), np.array(self._s.y)
        return None

    @property
    def step_size(self):
        return self._s.step_size

    def reset_state(self, y):
        """Continue from a corrected state y at the same t. The explicit Runge–Kutta methods keep
        their step size (their state is t, y, f); returns False for multistep/implicit methods,
        which the driver restarts instead."""
        if self.scipy_name not in ("RK45", "RK23", "DOP853"):
            return False
        self._s.y = np.array(y, dtype=float)
        self._s.f = self._s.fun(self._s.t, self._s.y)
        self.y = self._s.y.copy()
        self._dense_key = None             # the interpolant belongs to the state before the reset
        return True

    def dense(self, t):
        """The state at t inside the last step. The step's interpolant is built once (for DOP853 it
        costs 3 evaluations of the right-hand side) and serves every sample the step holds."""
        key = (self._s.t_old, self._s.t)
        if getattr(self, "_dense_key", None) != key:
            self._dense = self._s.dense_output()
            self._dense_key = key
        return self._dense(t)


for _name in SCIPY_METHODS:
    register_solver(_name)(type(f"{_name}Solver", (ScipySolver,), {"scipy_name": _name}))
