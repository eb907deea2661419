"""The time limit of a stage (``--time-limit``) and the exceptions of the limits, apart from the
symbolic budgets (nhstudy.derive.budget) so that the command line can set and catch them without
importing the symbolic engine (an unchanged re-run replayed from the cache never needs it)."""
from __future__ import annotations

import math

__all__ = ["STAGE_SECONDS", "stage_seconds", "set_stage_seconds", "BudgetExceeded", "StageTimeout"]

STAGE_SECONDS = 300.0            # the default of --time-limit: each stage (see README, "Limits")

_stage = [STAGE_SECONDS]


def stage_seconds() -> float:
    """The time limit of one stage (``--time-limit``), in seconds."""
    return _stage[0]


def set_stage_seconds(seconds: float) -> None:
    if not (isinstance(seconds, (int, float)) and math.isfinite(seconds) and seconds > 0):
        raise ValueError(f"a time limit is a positive number of seconds; found {seconds!r}")
    _stage[0] = float(seconds)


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
