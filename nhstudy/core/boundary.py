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

__all__ = ["fail_input", "EXIT_OK", "EXIT_FAILED", "EXIT_INPUT", "EXIT_INTERNAL", "Terminated", "describe",
           "handle_sigterm", "restore_sigterm", "internal_error_line", "interrupted_status", "install_start_handlers",
           "signal_received", "raise_if_signalled", "is_program", "exit_program"]

EXIT_OK, EXIT_FAILED, EXIT_INPUT, EXIT_INTERNAL = 0, 1, 2, 3
BUG_HINT = ("this is a bug in nhstudy, not in your files: please report it with the command and the input files "
            "(nhstudy --debug ... shows the traceback)")


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where the program is, so that it unwinds like Ctrl-C: staging folders are
    removed and an earlier report stays whole."""


_received: list = []          # the signals that arrived (SIGINT, SIGTERM), even if an import swallowed the exception


def _on_sigterm(signum, frame):
    _received.append(signal.SIGTERM)
    raise Terminated()


def _on_sigint(signum, frame):
    _received.append(signal.SIGINT)
    raise KeyboardInterrupt()


def _at_start(signum, frame):
    """A signal while the command line starts (its modules import, its arguments are read): nothing
    has been written yet, so the process ends here, 130 or 143, without a traceback."""
    try:
        os.write(2, b"\nnhstudy: interrupted\n")
    finally:
        os._exit(143 if signum == signal.SIGTERM else 130)


def is_program() -> bool:
    """Whether this process is the `nhstudy` program itself (``sys.argv[0]``), not one that imports nhstudy."""
    return Path(sys.argv[0] if sys.argv else "").name in ("nhstudy", "nhstudy.exe", "cli.py")


def install_start_handlers() -> None:
    """SIGINT and SIGTERM end a starting process with 130 / 143 (nhstudy.cli.commands calls this on import,
    before any heavy import); a command replaces them with handle_sigterm's while it runs. Only in
    the `nhstudy` program itself, never in a process that imports nhstudy.cli.commands."""
    if not is_program():
        return
    for sig in (signal.SIGINT, signal.SIGTERM):
        try:
            signal.signal(sig, _at_start)
        except (ValueError, OSError, AttributeError):     # not the main thread
            pass


def exit_program(code) -> None:
    """End the `nhstudy` program with ``code`` (a SystemExit's): flush, run the atexit callbacks,
    and leave without the interpreter's teardown of its modules (tenths of a second with sympy and
    LLVM loaded, during which Python has put SIGTERM back to its default: killed, -15). Until the
    end, a signal is answered by the start handlers: 130 / 143."""
    import atexit
    install_start_handlers()
    if code is None:
        code = EXIT_OK
    elif not isinstance(code, int):
        print(code, file=sys.stderr)
        code = EXIT_FAILED
    try:
        atexit._run_exitfuncs()
        sys.stdout.flush()
        sys.stderr.flush()
    finally:
        os._exit(code)


def handle_sigterm():
    """SIGTERM is handled like SIGINT (both raise, so that the command unwinds: staging folders are
    removed) until ``restore_sigterm(previous)`` (main thread only); returns the previous handlers."""
    try:
        return signal.signal(signal.SIGTERM, _on_sigterm), signal.signal(signal.SIGINT, _on_sigint)
    except (ValueError, OSError, AttributeError):     # not the main thread, or no SIGTERM
        return None


def restore_sigterm(previous) -> None:
    if previous is not None:
        try:
            signal.signal(signal.SIGTERM, previous[0])
            signal.signal(signal.SIGINT, previous[1])
        except (ValueError, OSError, TypeError):
            pass


def signal_received():
    """The first SIGINT / SIGTERM that arrived while a command ran, or None."""
    return _received[0] if _received else None


def raise_if_signalled(exc=None) -> None:
    """Re-raise a signal that a library turned into another exception (an extension module whose
    import was interrupted raises ImportError) or swallowed: it is never a missing package."""
    sig = signal_received()
    if sig is None:
        return
    if isinstance(exc, KeyboardInterrupt):
        raise exc
    raise (Terminated() if sig == signal.SIGTERM else KeyboardInterrupt()) from exc


def interrupted_status(exc) -> int:
    if isinstance(exc, Terminated) or (not isinstance(exc, KeyboardInterrupt) and signal_received() == signal.SIGTERM):
        return 143
    return 130


_PACKAGE = Path(__file__).resolve().parent.parent       # nhstudy/, wherever it is installed or checked out


def _is_ours(filename) -> bool:
    """A frame of the package itself: by its real location, not by a folder name in the path (a
    checkout named nhstudy holds tests and callers that are not the package)."""
    try:
        return Path(filename).resolve().is_relative_to(_PACKAGE)
    except (OSError, ValueError):
        return False


def describe(exc) -> str:
    """An exception as one line, with the innermost nhstudy frame it came from."""
    frames = traceback.extract_tb(exc.__traceback__)
    own = [f for f in frames if _is_ours(f.filename)]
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


def fail_input(exc) -> None:
    """Print an InputError's located problems on stderr, one a line, then how many and what became of
    the run, and end with exit 2 (every command's ending for bad input)."""
    import click
    for p in exc.problems:
        click.echo(f"error: {p}", err=True)
    n = len(exc.problems)
    tail = getattr(exc, "tail", "nothing was run.")      # an OutputFault (nhstudy.pipeline.outdir) says what was
    click.echo(f"{n} problem{'s' if n != 1 else ''} found; {tail}", err=True)
    sys.exit(EXIT_INPUT)
