"""Run one simulation: step a registered solver, sample it, stabilize it, and record what happened.

A failing integration (step-size collapse, NaN, overflow, a singular matrix, leaving the domain of
the equations, coming within nhstudy.simulate.charts.CHART_LIMIT of a frame's gimbal lock, an error
while the solver is set up, the step or wall-time limit) is not an exception: the result has status
``failed``, the time it stopped, why, and the trajectory so far.

Limits: at most ``max_steps`` steps (default nhstudy.study.load.MAX_STEPS) and ``wall_seconds`` of wall
time (default the stage limit, ``--time-limit``); the number of samples is bounded when the study is
validated.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field, fields

import numpy as np

from ..core.boundary import describe
from ..core.errors import NHStudyError
from .base import solver_class
from .charts import STOP_REASON, ChartWatch
from .native_loop import native_steps
from .stepdrift import StepDrift
from .system import SimSystem

__all__ = ["SimResult", "integrate", "FIXED_STEP_ENERGY_ERROR"]

# A fixed-step method has no error estimate to shrink its step by: its run fails once the energy
# error |E(t) - E(0) - W(t)| / max(1, |E(0)|) passes this (a symplectic step keeps it O(h^2) small
# on a motion it resolves; past the energy scale itself the step has jumped a singularity)
FIXED_STEP_ENERGY_ERROR = 1.0


@dataclass
class SimResult:
    name: str
    method: str
    status: str                         # "ok" | "failed"
    message: str | None
    t: np.ndarray                       # samples
    X: np.ndarray                       # samples x 2n: (q, u)
    W: np.ndarray                       # work of the non-conservative forces
    nfev: int = 0
    njev: int = 0
    nsteps: int = 0
    wall_s: float = 0.0
    t_stopped: float | None = None
    stabilize: str = "none"
    step: float | None = None
    extra: dict = field(default_factory=dict)

    @property
    def ok(self):
        return self.status == "ok"

    def __repr__(self):               # short: never the arrays (nhstudy.core.notebook)
        from ..core.notebook import short_repr
        span = f"t {float(self.t[0]):g}..{float(self.t[-1]):g}" if len(self.t) else "no samples"
        return short_repr("SimResult", self.name, self.method, self.status, span, f"{len(self.t)} samples",
                          f"nfev={self.nfev}")

    def _repr_html_(self):
        from ..core.notebook import simresult_html
        return simresult_html(self, self.extra.get("coordinates"))

    def _repr_latex_(self):
        from ..core.notebook import simresult_latex
        return simresult_latex(self)

    def to_data(self) -> dict:
        """The result as plain data (numbers, strings, arrays): what the stage cache stores."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @classmethod
    def from_data(cls, data: dict) -> "SimResult":
        return cls(**{f.name: data[f.name] for f in fields(cls) if f.name in data})


def _sample_times(t0, t1, samples):
    return np.linspace(t0, t1, samples)


def _failed_at_start(spec, x0, t0, started, message):
    x0 = np.asarray(x0, dtype=float)
    return SimResult(spec.name, spec.method, "failed", f"{message} (while setting up the solver at t = {t0:g})",
                     np.array([t0]), x0.reshape(1, -1), np.zeros(1), t_stopped=t0, stabilize=spec.stabilize,
                     wall_s=time.perf_counter() - started)


def integrate(problem, spec, x0, *, progress=None, t0=0.0, max_steps=None, wall_seconds=None) -> SimResult:
    """Integrate ``problem`` from state ``x0`` as the simulation ``spec`` says.

    ``spec`` has name, method, t_end, rtol, atol, samples, stabilize, step, max_step, baumgarte.
    ``progress(fraction)`` is called now and then. ``max_steps`` (default the study limit) and
    ``wall_seconds`` (default the stage limit, --time-limit) stop the run there, recorded as failed
    with the trajectory so far.
    """
    from ..core.limits import stage_seconds
    from ..core.limits import MAX_STEPS
    started = time.perf_counter()
    max_steps = MAX_STEPS if max_steps is None else max_steps
    wall_seconds = stage_seconds() if wall_seconds is None else wall_seconds
    t1 = float(spec.t_end)
    ts, ys = [], []
    extra = {}
    try:
        cls = solver_class(spec.method)
        system = SimSystem(problem, stabilize=spec.stabilize, baumgarte=spec.baumgarte)
        y0 = np.append(np.asarray(x0, dtype=float), 0.0)
        if not np.all(np.isfinite(y0)):
            return _failed_at_start(spec, x0, t0, started, "the initial state is not finite")

        def make(ta, ya, **more):
            return cls(system, ta, ya, t1, rtol=spec.rtol, atol=spec.atol, max_step=spec.max_step,
                       step=spec.step, **more)

        with np.errstate(all="ignore"):      # overflow and NaN are found in the state, and recorded
            solver = make(t0, y0)
    except Exception as exc:  # noqa: BLE001 - a solver that cannot start is a failed simulation
        return _failed_at_start(spec, x0, t0, started, _reason(exc))
    ts.append(t0)
    ys.append(y0)
    try:
        drift = StepDrift(problem, t0, y0[None, :-1])      # drift at every accepted step (and at samples)
    except Exception:  # noqa: BLE001 - an energy that cannot be evaluated at the start: samples only
        drift = None
    grid = _sample_times(t0, t1, spec.samples)
    stride = None
    if cls.fixed_step:
        stride = max(1, int(round(solver.nsteps_total / max(1, spec.samples - 1))))
        extra["step"] = solver.h
    watch = ChartWatch(problem)
    watch.update(t0, y0[:-1])
    native = native_steps(problem, system, spec, solver, grid)
    extra["loop"] = "native" if native is not None else "python"
    solver, status, message = _step_loop(spec, system, cls, make, solver, drift, grid, stride, ts, ys, extra,
                                         progress, max_steps, wall_seconds, started, t0, t1, watch, native)
    if native is not None and native.python_steps:
        extra["python_steps"] = native.python_steps     # steps scipy took off the C loop's fast path
    if status == "failed" and (not ts or ts[-1] < solver.t) and np.all(np.isfinite(solver.y)):
        ts.append(float(solver.t))               # the state where it stopped: the trajectory so far
        ys.append(solver.y.copy())
    if status == "failed" and "domain" not in (message or "") and extra.get("stopped_by") != STOP_REASON:
        why = _domain_hint(system, solver) or _singular_hint(problem, solver, np.asarray(x0, dtype=float))
        near = watch.hint()
        for part in (why, near):
            if part:
                message += f"; {part}"
    if watch:
        extra["coordinate_singularity"] = watch.record()
    res = _result(spec, system, solver, status, message, ts, ys, extra, drift, started)
    if progress is not None:
        progress(1.0)
    return res


def _step_loop(spec, system, cls, make, solver, drift, grid, stride, ts, ys, extra, progress, max_steps,
               wall_seconds, started, t0, t1, watch, native=None):
    """Step ``solver`` to the end (or until it fails or reaches a limit), sampling it into ``ts``,
    ``ys``; returns (solver, status, message): the solver it ended with (a projection may restart
    it) and how it ended. With ``native`` (a NativeSteps), chunks of steps are taken by the C loop
    and a step off its fast path by the solver itself."""
    status, message = "ok", None
    k = 1                                         # next sample to produce
    last_report = 0.0
    try:
        while solver.status == "running":
            if _steps(solver) >= max_steps:
                status, message = "failed", (f"stopped at t = {solver.t:.6g} after {_steps(solver)} steps, the "
                                             f"limit of one simulation; a larger step (or t_end) may be meant")
                break
            if time.perf_counter() - started > wall_seconds:
                status, message = "failed", (f"stopped at t = {solver.t:.6g} after {wall_seconds:g} s of wall "
                                             f"time, the limit of one simulation (--time-limit, or what was left of "
                                             f"--total-time-limit)")
                extra["wall_limited"] = True      # depends on the machine: never reused from a cache
                break
            if native is not None and native.hold == 0:
                k, stop = _native_chunk(native, solver, system, drift, watch, k, max_steps, ts, ys, extra)
                if stop is not None:
                    status, message = stop
                    break
                if progress is not None and (solver.t - last_report) > 0.02 * (t1 - t0):
                    last_report = solver.t
                    progress((solver.t - t0) / (t1 - t0))
                continue
            if native is not None:
                native.hold -= 1
                native.python_steps += 1
            with np.errstate(all="ignore"):
                solver.step()
            if solver.status == "failed":
                status, message = "failed", solver.message
                break
            x = solver.y[:-1]
            why = system.domain_violation(solver.t, x, step=True)
            if why:
                status, message = "failed", f"{why} at t = {solver.t:.6g}"
                break
            near = watch.update(solver.t, x)
            if near:
                status, message = "failed", near
                extra["stopped_by"] = STOP_REASON
                break
            t_step = solver.t
            solver, kept, k = _sample_step(spec, system, cls, make, solver, grid, k, stride, ts, ys)
            if drift is not None:
                drift.update(t_step, kept[None, :])
                if cls.fixed_step and drift.energy[0] > FIXED_STEP_ENERGY_ERROR:
                    status, message = "failed", _energy_blowup(drift.energy[0], t_step, solver)
                    break
            if progress is not None and (solver.t - last_report) > 0.02 * (t1 - t0):
                last_report = solver.t
                progress((solver.t - t0) / (t1 - t0))
    except NHStudyError as exc:                   # SingularSystemError and friends
        status, message = "failed", str(exc)
    except Exception as exc:  # noqa: BLE001 - whatever stops a step is a recorded failure, with the reason
        status, message = "failed", f"{_reason(exc)} in the step from t = {solver.t:.6g}"
    return solver, status, message


def _native_chunk(native, solver, system, drift, watch, k, max_steps, ts, ys, extra):
    """A chunk of steps by the C loop, then for all of them what the loop above does after each
    step: the domain, the chart watch, the drift, the samples; returns (k, None) or, where a step
    stops the run, (k, (status, message)) with the solver at that step, as the loop would leave it.
    Should a check raise, the chunk is dropped and the rest of the run is the Python loop's, which
    then meets the error at its own step."""
    start = (solver.t, solver.y)
    m, code = native.run(solver, k, max_steps - _steps(solver))
    if m == 0:
        return k, None
    T, Y = native.T[:m], native.Y[:m]
    saved = (getattr(system, "_domain_last", None), watch.closest)
    try:
        stop, why, by = _chunk_checks(system, watch, T, Y)
        kept = m if stop is None else stop              # steps sampled and counted in the drift
        if kept and drift is not None:
            drift.update_steps(T[:kept], Y[:kept])
    except Exception:  # noqa: BLE001 - the Python loop takes these steps again and records what happens
        system._domain_last, watch.closest = saved
        native.hold = max_steps
        return k, None
    if by:
        extra["stopped_by"] = by
    if kept:
        k_new = int(native.KS[kept - 1])
        for i in range(k, k_new):
            ts.append(float(native.grid[i]))
            ys.append(native.samples[i].copy())
        k = k_new
    last = m - 1 if stop is None else stop
    system.nfev += int(native.NF[last, 0 if stop is not None else 1])    # a stopped step: no interpolant
    native.commit(solver, start, last, whole=last == m - 1)
    return k, (None if stop is None else ("failed", why))


def _chunk_checks(system, watch, T, Y):
    """(the step that stops the run or None, why, stopped_by): the domain, then the chart watch on
    the steps before the domain's stop."""
    stop, why, by = None, None, None
    found = system.domain_violation_steps(T, Y[:, :-1])
    if found is not None:
        stop, why = found[0], f"{found[1]} at t = {T[found[0]]:.6g}"
    near = watch.update_steps(T[:stop], Y[:stop, :-1]) if stop != 0 else None
    if near is not None:
        (stop, why), by = near, STOP_REASON
    return stop, why, by


def _sample_step(spec, system, cls, make, solver, grid, k, stride, ts, ys):
    """The samples up to the step just taken (every ``stride``-th step of a fixed-step method, the
    grid's times otherwise), and a projection's restart; returns (solver, kept, k): the solver to go
    on with, the state the motion continues from (projected, if it projects) and the next sample."""
    kept = solver.y
    if cls.fixed_step:
        if solver.nsteps % stride == 0 or solver.status == "finished":
            ts.append(solver.t)
            ys.append(solver.y.copy())
    else:
        while k < len(grid) and grid[k] <= solver.t:
            yk = solver.dense(grid[k]) if grid[k] < solver.t else solver.y.copy()
            if spec.stabilize == "projection":
                yk = system.project(float(grid[k]), np.array(yk))
            ts.append(float(grid[k]))
            ys.append(np.array(yk))
            k += 1
        if spec.stabilize == "projection":
            y = kept = system.project(solver.t, solver.y)
            if solver.status == "running" and not _reset(solver, y):
                if _beyond_tolerance(solver, y, spec):
                    solver = _restart(make, solver, y)   # restart from the projected state
                else:
                    kept = solver.y      # within the error it accepts: its history goes on
    return solver, kept, k


def _result(spec, system, solver, status, message, ts, ys, extra, drift, started):
    """The SimResult of the samples ``ts``, ``ys`` and how the run ended."""
    Y = np.array(ys)
    res = SimResult(spec.name, spec.method, status, message, np.array(ts), Y[:, :-1], Y[:, -1],
                    nfev=system.nfev, njev=system.njev, nsteps=_steps(solver), wall_s=time.perf_counter() - started,
                    t_stopped=float(solver.t) if status == "failed" else None, stabilize=spec.stabilize,
                    step=extra.get("step"), extra=extra)
    res.extra["steps"] = _steps(solver)
    if drift is not None:
        res.extra["step_drift"] = drift.record(0)
    if hasattr(solver, "newton_iterations"):
        res.extra["newton_iterations"] = solver.newton_iterations
        res.extra["jacobian_updates"] = solver.jacobian_updates
    return res


def _energy_blowup(error, t, solver) -> str:
    return (f"the energy error reached {error:.3g} at t = {t:.6g} (relative to max(1, |E(0)|); a fixed-step method "
            f"stops past {FIXED_STEP_ENERGY_ERROR:g}): the step {solver.h:.3g} does not resolve the motion there "
            f"(a singularity or a blow-up); try a smaller step or an adaptive method")


def _reason(exc) -> str:
    if isinstance(exc, NHStudyError):
        return str(exc)
    if isinstance(exc, (FloatingPointError, ZeroDivisionError, OverflowError, np.linalg.LinAlgError, ValueError)):
        return f"{type(exc).__name__}: {exc}"
    return describe(exc)


def _steps(solver):
    return getattr(solver, "_total_steps", 0) + solver.nsteps


def _restart(make, solver, y):
    """A fresh solver at the projected state (scipy's multistep memory would be invalid)."""
    total = _steps(solver)
    h = getattr(solver, "step_size", None)
    new = make(solver.t, y, first_step=h) if h else make(solver.t, y)
    new._total_steps = total
    return new


def _beyond_tolerance(solver, y, spec):
    """Whether the projection moved the state by more than the solver's own error tolerance
    (atol + rtol |y| in some component). A multistep method (BDF, LSODA) restarts at order 1 with
    a new history: restarting it after every step keeps it at order 1 and at tiny steps (LSODA on
    the knife edge reached t = 0.016 of 20 in 15 s), so it is restarted only past its tolerance."""
    scale = spec.atol + spec.rtol * np.maximum(np.abs(y), np.abs(solver.y))
    return bool(np.any(np.abs(y - solver.y) > scale))


def _reset(solver, y):
    reset = getattr(solver, "reset_state", None)
    return bool(reset and reset(y))


def _singular_hint(problem, solver, x0):
    """Why a step size may have collapsed: a (nearly) singular mass matrix at the last state
    (smallest singular value tiny against the size of M at the start)."""
    try:
        s = np.linalg.svd(problem.mass_matrix(solver.t, solver.y[:-1]), compute_uv=False)
        scale = float(np.linalg.norm(problem.mass_matrix(0.0, x0), 2))
    except Exception:  # noqa: BLE001 - a hint only
        return None
    if not np.all(np.isfinite(s)) or s.min() < 1e-8 * max(scale, 1e-300):
        return (f"the mass matrix is (nearly) singular there (smallest singular value {s.min():.3g}, "
                f"{scale:.3g} at the start)")
    return None


def _domain_hint(system, solver):
    try:
        return system.domain_violation(solver.t, solver.y[:-1])
    except Exception:  # noqa: BLE001 - a hint only
        return None


