"""The PDF's formulas drawn while the run still computes.

ziamath draws the PDF's formulas in pure Python when the report is typeset: on the pseudo-rigid
disc's report 9.7 s of CPU, nearly all of it the claims' long differences and the equations of
motion, which are known well before the report is written. While the run computes on one core, a
process of its own draws the formulas of each record the run hands it (the equations once derived,
each claim once decided) into the disk cache of drawings (nhstudy.report.pdf._drawn_svg), and the
PDF finds them there. The PDF is the same either way (a drawing depends on the formula and the code
only); whatever the process has not reached when the PDF is typeset is drawn then, as before.

It runs only where it can help: a core to spare (at least two, and the load average of the last minute
below the cores less a half: on a machine already busy the process would take the computation's CPU
and gain nothing — measured on 2 busy cores, the disc's run took 53 s with it against 44 s without),
the disk cache on, ziamath installed and fork available; never for a run without a PDF, nor with
``NHSTUDY_PREDRAW=0`` (how the benchmark measures the run without it). Whether it runs changes
only how long the PDF takes, never what it shows. It is stopped before the PDF is typeset and whenever the
run ends; it also ends on its own once the run that started it is gone.
"""
from __future__ import annotations

import os
import queue as _queue
import signal
from pathlib import Path

__all__ = ["Predrawer", "start_predrawing", "draw_record", "core_to_spare"]


class Predrawer:
    """A process drawing the formulas of the (partial) results records handed to :meth:`add`."""

    def __init__(self, out_dir: Path, ctx):
        self._queue = ctx.Queue()
        self._process = ctx.Process(target=_serve, args=(self._queue, Path(out_dir), os.getpid()),
                                    name="nhstudy-predraw", daemon=True)
        self._process.start()

    def add(self, record: dict) -> None:
        """Draw the formulas a report of ``record`` (a part of results.json: {"claims": [...]}, ...)
        shows. Never blocks and never fails the run."""
        if self._process is None:
            return
        try:
            self._queue.put(record)
        except Exception:  # noqa: BLE001 - a record that cannot be sent is drawn with the PDF
            pass

    def stop(self) -> None:
        """End the process (what it drew is in the cache); idempotent."""
        process, self._process = self._process, None
        if process is None:
            return
        process.terminate()
        process.join(5)
        if process.is_alive():       # pragma: no cover - a process that ignores SIGTERM
            process.kill()
            process.join(5)
        self._queue.cancel_join_thread()
        self._queue.close()


def start_predrawing(out_dir: Path) -> Predrawer | None:
    """A :class:`Predrawer`, or None where it cannot help (one core, no disk cache, no ziamath,
    no fork)."""
    if os.environ.get("NHSTUDY_PREDRAW", "").strip() in ("0", "false", "no", "off") or not core_to_spare():
        return None
    from ..cache import enabled as cache_enabled
    from .pdf import _ziamath
    if not cache_enabled() or _ziamath() is None:
        return None
    import multiprocessing
    try:
        ctx = multiprocessing.get_context("fork")
        return Predrawer(out_dir, ctx)
    except (ValueError, OSError):       # no fork on this platform, or no process to be had
        return None


def core_to_spare() -> bool:
    """At least two cores, and the last minute's load average below the cores less a half (a run just
    before this one counts about 1)."""
    cores = os.cpu_count() or 1
    try:
        load = os.getloadavg()[0]
    except (OSError, AttributeError):       # no load average on this platform: assume busy
        return False
    return cores >= 2 and load < cores - 0.5


def _serve(queue, out_dir: Path, parent: int) -> None:
    """The process: draw each record's formulas, the longest first, until stopped or orphaned."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)      # the run handles ^C; this is ended by it
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    seen = set()
    while True:
        try:
            record = queue.get(timeout=1.0)
        except _queue.Empty:
            if os.getppid() != parent:                  # the run is gone
                return
            continue
        try:
            draw_record(record, out_dir, seen)
        except Exception:  # noqa: BLE001 - a record the report cannot render alone: drawn with the PDF
            continue


def draw_record(record: dict, out_dir: Path, seen: set | None = None) -> list:
    """Draw (into the disk cache) the formulas a report of ``record`` asks for, the longest first,
    less those in ``seen`` (which gets them); returns their keys (latex, display, width)."""
    from .pdf import _first_pass, formula_layout, longest_first
    seen = set() if seen is None else seen
    _, wanted = _first_pass(record, out_dir)
    keys = longest_first(set(wanted) - seen)
    for key in keys:
        formula_layout(*key)
        seen.add(key)
    return keys
