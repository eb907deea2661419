"""The time limit of a stage (``--time-limit``) and the exceptions of the limits, apart from the
symbolic budgets (nhstudy.input.budget) so that the command line can set and catch them without
importing the symbolic engine (an unchanged re-run replayed from the cache never needs it)."""
from __future__ import annotations

import math
import time

__all__ = ["STAGE_SECONDS", "MAX_STAGE_SECONDS", "TOTAL_FACTOR", "stage_seconds", "set_stage_seconds",
           "capped_seconds", "total_seconds", "set_total_seconds", "start_total", "stop_total", "total_reached",
           "total_reason", "BudgetExceeded", "StageTimeout", "MAX_SAMPLES", "MAX_STEPS", "MAX_MEMBERS",
           "MAX_ENSEMBLE_POINTS", "ENSEMBLE_BYTES_PER_VALUE", "MAX_ENSEMBLE_BYTES"]

STAGE_SECONDS = 300.0            # the default of --time-limit: each stage (see README, "Limits")
MAX_STAGE_SECONDS = 86400.0      # the largest time limit anywhere (--time-limit, a sweep's time_limit): a day

TOTAL_FACTOR = 10                # the default of --total-time-limit: 10 x --time-limit for a whole run

_stage = [STAGE_SECONDS]
_total = [None]                  # --total-time-limit, None: TOTAL_FACTOR x the stage limit
_deadline = [None]               # (time.monotonic() at which the run's budget ends, its seconds) while a run runs


def stage_seconds() -> float:
    """The time limit of one stage (``--time-limit``), in seconds; while a run has a total budget
    (``--total-time-limit``), never more than what is left of it (at least a millisecond)."""
    if _deadline[0] is None:
        return _stage[0]
    return max(min(_stage[0], _deadline[0][0] - time.monotonic()), 1e-3)


def total_seconds() -> float:
    """The time limit of a whole run (``--total-time-limit``, default TOTAL_FACTOR x ``--time-limit``)."""
    return _total[0] if _total[0] is not None else TOTAL_FACTOR * _stage[0]


def set_total_seconds(seconds) -> None:
    if seconds is not None and not (isinstance(seconds, (int, float)) and math.isfinite(seconds)
                                    and 0 < seconds <= TOTAL_FACTOR * MAX_STAGE_SECONDS):
        raise ValueError(f"a total time limit is a positive number of seconds, at most "
                         f"{TOTAL_FACTOR * MAX_STAGE_SECONDS:g}; found {seconds!r}")
    _total[0] = None if seconds is None else float(seconds)


def start_total() -> None:
    """The run's budget starts now (nhstudy.pipeline.run.run_study)."""
    seconds = total_seconds()
    _deadline[0] = (time.monotonic() + seconds, seconds)


def stop_total() -> None:
    _deadline[0] = None


def total_reached() -> bool:
    return _deadline[0] is not None and time.monotonic() >= _deadline[0][0]


def total_reason() -> str:
    seconds = _deadline[0][1] if _deadline[0] is not None else total_seconds()
    return (f"not run: the run reached its total time limit ({seconds:g} s, --total-time-limit; default "
            f"{TOTAL_FACTOR} x --time-limit)")


def set_stage_seconds(seconds: float) -> None:
    if not (isinstance(seconds, (int, float)) and math.isfinite(seconds) and 0 < seconds <= MAX_STAGE_SECONDS):
        raise ValueError(f"a time limit is a positive number of seconds, at most {MAX_STAGE_SECONDS:g}; "
                         f"found {seconds!r}")
    _stage[0] = float(seconds)


def capped_seconds(own: float) -> float:
    """A limit of the input's own (a sweep's ``time_limit`` per point) under ``--time-limit``: the smaller."""
    return min(float(own), stage_seconds())


class BudgetExceeded(Exception):
    """A symbolic computation went past its time or size budget; the message says which."""

    def __init__(self, message: str, what: str = "", seconds: float | None = None, work: str | None = None):
        super().__init__(message)
        self.what, self.seconds, self.work = what, seconds, work


class StageTimeout(BaseException):
    """A stage went past its time limit (``--time-limit``); the message names the stage and what it
    was working on."""

    def __init__(self, message: str, what: str = "", seconds: float | None = None, work: str | None = None):
        super().__init__(message)
        self.what, self.seconds, self.work = what, seconds, work

# limits of one simulation (README, "Limits"): output points, and steps implied by step or max_step;
# steps and wall time are also enforced while integrating (nhstudy.simulate.driver)
MAX_SAMPLES = 100_000
MAX_STEPS = 50_000_000
# an ensemble (initial: a list, or a grid of {from, to, num}): at most MAX_MEMBERS initial states, and
# members x samples at most MAX_ENSEMBLE_POINTS output points (rows of its CSV)
MAX_MEMBERS = 1000
MAX_ENSEMBLE_POINTS = 1_000_000
# and its memory: each output point holds t, the member, q, u, the multipliers, E, W, the energy error,
# phi and the residuals (ensemble_values_per_point), each value costing ENSEMBLE_BYTES_PER_VALUE bytes
# while it is integrated, measured and written (89 measured: n_trailer, 1000 x 1000, 41 values a point,
# 3.66 GB, 797 MB of CSV); at most MAX_ENSEMBLE_BYTES (1.5 GiB), which keeps the CSV near 300 MB
# and lets a small system have all of MAX_ENSEMBLE_POINTS (the knife edge: 13 values, 1.25 GB)
ENSEMBLE_BYTES_PER_VALUE = 96
MAX_ENSEMBLE_BYTES = 3 << 29
