"""The simulations of a Monte Carlo chunk: integrated together in lockstep, or one after the other.

    results = integrate_members(problem, spec, X0, per_point_seconds, batch=True)

**Batched** (the default, when :func:`batchable`: an explicit Runge-Kutta method, RK45, RK23 or
DOP853, without stabilization): the chunk's members go through
:func:`nhstudy.simulate.lockstep.integrate_lockstep`: each member takes the steps of its own run
(scipy's step logic and error control carried out per member), and the stages of all members are
evaluated in one call of the vectorised right-hand side. So every member meets rtol/atol at every
step exactly as its single run does, and its trajectory is that run's to rounding (the same steps
and evaluations; tests/simulate/test_lockstep.py, tests/sweeps/test_members.py): its outcomes are
the serial path's, except where the motion itself amplifies rounding into a different outcome
(benchmarks/SWEEPS.md). Which samples share a chunk is fixed by the sweep (nhstudy.sweeps.plan),
never by the engine, so a chunk gives the same result on any worker, serially or distributed. A
member off the plain path (a failure, the step limit) is integrated again alone and recorded as a
single run. The wall-time limit of the chunk is the per-point limit times its members, never more than ``--time-limit``.

(Not :func:`nhstudy.simulate.ensemble.integrate_ensemble`, which shares the steps between members:
sized for whichever member is hardest at each moment, 15 757 steps for the rattleback's 60 samples
where the longest member alone takes 7 590, and each member's trajectory only within the
tolerance's global consequence of its own run.)

**Serial** (other methods, stabilized runs, or ``batch=False``: a sweep's ``batch: false``): one
:func:`nhstudy.simulate.integrate` per member, each under the per-point limit.

**In the C step loop** (a batchable method on a problem compiled for backend c, whose runs step in
C: nhstudy.simulate.native_loop): one :func:`nhstudy.simulate.integrate` per member as well, each
member's own steps in C, instead of the lockstep: 3.4 s of CPU against 16.7 s for the lockstep on
the same C right-hand side (the 60 rattleback_reversals members of 15 s, the same steps each;
benchmarks/SWEEPS.md).
"""
from __future__ import annotations

import numpy as np

__all__ = ["integrate_members", "batchable", "integration_mode"]


LOCKSTEP = ("each member its own steps (scipy's step logic and error control per member, as its single run), "
            "the stages of all members in one vectorised call of the right-hand side")
NATIVE = ("each member alone in the C step loop of its backend-c right-hand side (scipy's step logic and error "
          "control, as its single run)")


def batchable(spec) -> bool:
    """Whether the simulation ``spec``'s members can be integrated together in lockstep."""
    from ..simulate.lockstep import LOCKSTEP_METHODS
    return spec.method in LOCKSTEP_METHODS and spec.stabilize == "none"


def integration_mode(spec, batch: bool = True, native: bool = False) -> str:
    """How a Monte Carlo sweep of ``spec`` integrates its members, in words (for the summary);
    ``native``: its problems are compiled for backend c."""
    if batch and batchable(spec):
        return f"{spec.method}; {NATIVE}" if native else f"batched per chunk ({spec.method}; {LOCKSTEP})"
    why = ("batch: false" if not batch else
           f"stabilize: {spec.stabilize}" if spec.stabilize != "none" else f"{spec.method} is not batched")
    return f"serial, one integration per member ({why})"


def integrate_members(problem, spec, X0, per_point_seconds: float, *, batch: bool = True,
                      stage_seconds: float | None = None) -> list:
    """The SimResult of each initial state in ``X0`` (a list of states), in order."""
    if not len(X0):
        return []
    from ..simulate.native_loop import takes_native_loop
    if batch and batchable(spec) and not takes_native_loop(problem, spec):
        from ..simulate.lockstep import integrate_lockstep
        # the chunk's members share one clock: the per-point limit times the members, never past
        # --time-limit (``stage_seconds``, as the main process has it: a worker does not know it)
        wall = per_point_seconds * len(X0)
        return integrate_lockstep(problem, spec, np.array(X0, dtype=float),
                                  wall_seconds=wall if stage_seconds is None else min(wall, stage_seconds))
    from ..simulate import integrate
    return [integrate(problem, spec, x0, wall_seconds=per_point_seconds) for x0 in X0]
