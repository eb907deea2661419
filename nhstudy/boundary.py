"""The last error boundary of every command: never a traceback, never a silent hang.

Exit status (DESIGN.md):

    0  every check passed            1  a check failed (a recorded failure, with its reason)
    2  invalid input or usage, each problem with file, line and YAML path, or a limit reached
    3  an internal error: a bug in nhstudy, printed as one line with a bug-report hint
       (``nhstudy --debug ...`` shows the traceback)
  130  interrupted (Ctrl-C)        143  terminated (SIGTERM): handled like an interrupt

Each stage has its own boundary inside (a located InputError, a recorded ``failed`` status, an
``undetermined`` claim); what reaches this one unhandled is, by definition, a bug.
"""
from __future__ import annotations

import os
import signal
import sys
import traceback
from pathlib import Path

__all__ = ["EXIT_OK", "EXIT_FAILED", "EXIT_INPUT", "EXIT_INTERNAL", "Terminated", "describe",
           "handle_sigterm", "restore_sigterm", "internal_error_line", "interrupted_status"]

EXIT_OK, EXIT_FAILED, EXIT_INPUT, EXIT_INTERNAL = 0, 1, 2, 3
BUG_HINT = ("this is a bug in nhstudy, not in your files: please report it with the command and the input files "
            "(nhstudy --debug ... shows the traceback)")


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where the program is, so that it unwinds like Ctrl-C: staging folders are
    removed and an earlier report stays whole."""


def _on_sigterm(signum, frame):
    raise Terminated()


def handle_sigterm():
    """SIGTERM is handled like SIGINT until ``restore_sigterm(previous)`` (main thread only);
    returns the previous handler."""
    try:
        return signal.signal(signal.SIGTERM, _on_sigterm)
    except (ValueError, OSError, AttributeError):     # not the main thread, or no SIGTERM
        return None


def restore_sigterm(previous) -> None:
    if previous is not None:
        try:
            signal.signal(signal.SIGTERM, previous)
        except (ValueError, OSError):
            pass


def interrupted_status(exc) -> int:
    return 143 if isinstance(exc, Terminated) else 130


def describe(exc) -> str:
    """An exception as one line, with the innermost nhstudy frame it came from."""
    frames = traceback.extract_tb(exc.__traceback__)
    own = [f for f in frames if f"{os.sep}nhstudy{os.sep}" in f.filename]
    where = (own or frames)[-1] if frames else None
    at = f" (in {Path(where.filename).name}:{where.lineno})" if where else ""
    text = str(exc)
    if len(text) > 300:
        text = text[:300] + " ..."
    return f"{type(exc).__name__}: {text}{at}"


def internal_error_line(exc) -> str:
    return f"nhstudy: internal error: {describe(exc)}; {BUG_HINT}"


def debug_wanted(flag: bool) -> bool:
    return bool(flag) or os.environ.get("NHSTUDY_DEBUG", "").strip().lower() in ("1", "true", "yes", "on")


def report_internal(exc, debug: bool) -> int:
    """Print an internal error (one line, or the traceback with debug) and return exit status 3."""
    if debug_wanted(debug):
        traceback.print_exception(type(exc), exc, exc.__traceback__, file=sys.stderr)
    print(internal_error_line(exc), file=sys.stderr, flush=True)
    return EXIT_INTERNAL
