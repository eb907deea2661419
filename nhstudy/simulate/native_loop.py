"""The step loop of RK45, RK23 and DOP853 in compiled code, for a problem whose right-hand side is
C (backend ``c``: numeric/native.py builds it, numeric/rk_loop.py is its C).

Through scipy a step of DOP853 on the 10-link pendulum costs about 12 evaluations of 0.9 us in the
C function and about 100 us of Python around them. The same module that holds the right-hand side
also holds a step loop (``steps``): scipy's RungeKutta step (the tableau read from scipy when the
module is built, its error norm, its step-size control, its dense output and DOP853's three extra
stages for the interpolant), calling the right-hand side directly. It takes up to a chunk of
accepted steps, writing each step's (t, y), the evaluation counts and the samples at the grid times
inside it, and returns; the driver then does for the chunk at once what it does after every step
of the Python loop: the domain of the equations, the coordinate-singularity watch, the drift at
every accepted step, the step and wall-time limits, progress. A check that stops the run at a step
of the chunk stops it there exactly as the Python loop would (the samples up to that step, the
evaluation count of that step without its interpolant).

Anything unusual in the C loop (a pivot flag of the unrolled solve below SINGULAR_RTOL, a value that
is not finite, a step below scipy's minimum) ends the chunk at the start of that step: the scipy
solver is set to that state (t, y, f, the step size) and takes the step itself, by the problem's
own right-hand side, so the result there is the Python loop's (an LU solve, a located
SingularSystemError, scipy's message). The C loop then goes on from scipy's state.

Used when the problem has the C module, the method is one of these three, the simulation does not
stabilize, and dW/dt is 0 or the power of the forces alone (the core's own output); everything else
steps in the Python loop. ``SimResult.extra["loop"]`` says which loop ran ("native" or "python").
"""
from __future__ import annotations

import time

import numpy as np

from ..numeric.native import LOOP_METHODS

__all__ = ["NativeSteps", "native_steps", "takes_native_loop"]

_FINISHED, _FALLBACK = 1, 2
CHUNK_MAX = 2048        # steps per call at most; the chunk grows from 16 while a call takes < 20 ms
ENABLED = True          # False: every run steps in the Python loop (the benchmark's and the tests' twin)


def takes_native_loop(problem, spec, system=None) -> bool:
    """Whether :func:`nhstudy.simulate.integrate` steps ``spec`` on ``problem`` in the C loop."""
    native = getattr(problem, "_native", None)
    if not ENABLED or native is None or native.steps is None or spec.method not in LOOP_METHODS \
            or spec.stabilize != "none":
        return False
    if system is None:
        from .system import SimSystem
        system = SimSystem(problem, domain=False)
    return not system.has_work or system._power_with_rhs    # else dW/dt needs more than the core's power


def native_steps(problem, system, spec, solver, grid):
    """A :class:`NativeSteps` for this run, or None where the Python loop is the one to step it."""
    s = getattr(solver, "_s", None)
    if s is None or not takes_native_loop(problem, spec, system):
        return None
    if s.direction != 1 or s.t_bound <= s.t or s.y.dtype != np.float64 or len(s.y) != 2 * problem.n + 1:
        return None
    return NativeSteps(problem, solver, grid, power=system._power_with_rhs)


class NativeSteps:
    """The C loop on one run: :meth:`run` takes a chunk from the scipy solver's state,
    :meth:`commit` moves the solver to one of its steps."""

    def __init__(self, problem, solver, grid, power):
        s = solver._s
        N = len(s.y)
        self._call = problem._native.steps
        self._buffer = problem._buf                     # holds the runtime parameters
        self.ipar = np.zeros(6, dtype=np.int64)
        self.ipar[0] = LOOP_METHODS.index(solver.scipy_name)
        self.ipar[5] = int(power)
        self.par = np.zeros(6)
        self.par[2:5] = s.t_bound, s.max_step, s.rtol
        self.atol = np.array(np.broadcast_to(s.atol, (N,)), dtype=float)
        self.grid = np.ascontiguousarray(grid, dtype=float)
        self.samples = np.empty((len(self.grid), N))
        self.T, self.Y = np.empty(CHUNK_MAX), np.empty((CHUNK_MAX, N))
        self.NF = np.zeros((CHUNK_MAX, 2), dtype=np.int64)
        self.KS = np.zeros(CHUNK_MAX, dtype=np.int64)
        self.y, self.f = np.empty(N), np.empty(N)
        self.wanted = 16
        self.hold = 0                 # Python steps to take before the C loop is tried again
        self._backoff = 1
        self.python_steps = 0         # steps the scipy solver took itself (off the C fast path)

    def run(self, solver, k, limit):
        """Up to ``limit`` steps from the solver's state, the next sample being ``k``: (steps, code)."""
        s = solver._s
        self.par[0], self.par[1] = s.t, s.h_abs
        self.par[5] = s.h_previous if s.h_previous is not None else 0.0
        self.y[:] = s.y
        self.f[:] = s.f
        self.ipar[1] = k
        self.ipar[2] = max(0, min(self.wanted, limit, CHUNK_MAX))
        started = time.perf_counter()
        self._call(self.ipar, self.par, self.atol, self.y, self.f, self.grid, self.samples, self.T, self.Y,
                   self.NF, self.KS, self._buffer)
        took = time.perf_counter() - started
        m, code = int(self.ipar[3]), int(self.ipar[4])
        if took < 0.02 and m == self.ipar[2]:
            self.wanted = min(2 * self.wanted, CHUNK_MAX)
        elif took > 0.1:
            self.wanted = max(self.wanted // 2, 1)
        if code == _FALLBACK:         # scipy takes the next step(s); the C loop again after them
            self._backoff = 1 if m else min(2 * self._backoff, 64)
            self.hold = self._backoff
        return m, code

    def commit(self, solver, start, last, whole):
        """The solver (and its scipy solver) at step ``last`` of the chunk; ``start`` is the state
        (t, y) the chunk began from; ``whole``: ``last`` is the chunk's last step, whose f and next
        step size the C loop returned."""
        s = solver._s
        t_prev, y_prev = (self.T[last - 1], self.Y[last - 1]) if last else start
        s.t_old, s.y_old = float(t_prev), np.array(y_prev)
        s.t, s.y = float(self.T[last]), self.Y[last].copy()
        if whole:
            s.f, s.h_abs, s.h_previous = self.f.copy(), float(self.par[1]), float(self.par[5])
        solver.t_old, solver.y_old = s.t_old, s.y_old.copy()
        solver.t, solver.y = s.t, s.y.copy()
        solver.nsteps += last + 1
        solver._dense_key = None          # scipy's interpolant would be of its own last step
        if s.t - s.t_bound >= 0:
            s.status = solver.status = "finished"
