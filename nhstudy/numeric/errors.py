"""Errors of the numeric stages."""
from __future__ import annotations

from ..core.errors import NHStudyError

__all__ = ["SingularSystemError", "NotCompiledError", "describe_state"]


def describe_state(names, t, x) -> str:
    pairs = ", ".join(f"{n}={float(v):.6g}" for n, v in zip(names, x))
    return f"t={float(t):.6g}, {pairs}"


class SingularSystemError(NHStudyError, ArithmeticError):
    """The mass matrix (or the saddle-point matrix [[M, A^T], [A, 0]]) is singular at a state."""

    def __init__(self, what: str, names, t, x, detail: str = ""):
        self.t = float(t)
        self.state = dict(zip(names, (float(v) for v in x)))
        msg = f"the {what} is singular at {describe_state(names, t, x)}"
        if detail:
            msg += f" ({detail})"
        super().__init__(msg)


class NotCompiledError(NHStudyError, TypeError):
    """A numeric stage was handed a symbolic object; the message says which step is missing."""
