"""The output directory of a run: checked before any work, built aside, swapped in whole.

* ``check_out_dir(path)``: ``--out`` must be a directory that nhstudy may replace (a new path, an
  empty directory or an earlier report), not a regular file, not a symbolic link (dangling or not:
  a link is refused rather than silently replaced; give the directory it points to), not a
  non-empty folder of something else, and its parent must be writable. Each is an input error
  (exit 2) before anything is derived.
* ``staging_dir(out_dir)``: a fresh ``.NAME.staging-*`` folder next to it. While a run is alive
  its staging folder is locked (flock on the folder itself); the next run into the same place
  removes the staging and ``.NAME.old-*`` folders that no live run holds (a killed run's), after
  putting back an earlier report that a kill in the middle of a swap left only as ``.NAME.old-*``.
* ``swap_in(staging, out_dir)``: replaces ``out_dir`` by renames under a lock file in the parent
  (``.NAME.lock``, removed afterwards), so two runs finishing at the same instant both succeed
  and the later one's report is the one left, whole.

Where ``fcntl`` is missing (Windows) the locks are skipped; the renames are the same.
"""
from __future__ import annotations

import errno
import os
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path

from .errors import InputError, Problem

try:
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None

__all__ = ["check_out_dir", "staging_dir", "swap_in", "release", "REPORT_MARKERS"]

REPORT_MARKERS = ("results.json", "report.html", "report.pdf")
_held: dict = {}          # staging path -> fd holding its lock for the life of the run


def _refuse(path, message):
    raise InputError([Problem(f"--out {path}", "", message)])


def check_out_dir(out_dir) -> Path:
    """``out_dir`` as a Path if a run may write there; otherwise an InputError that says why."""
    out = Path(out_dir)
    if out.name in ("", ".", ".."):
        out = Path(os.path.abspath(out))
    if out.is_symlink():
        target = os.readlink(out)
        state = "" if out.exists() else ", which does not exist"
        _refuse(out, f"is a symbolic link (to '{target}'{state}); a report replaces its directory, so nhstudy "
                     f"does not follow links: give the directory itself as --out")
    if out.exists() and not out.is_dir():
        _refuse(out, "is a regular file, not a directory; expected a directory for the report (a new path, an "
                     "empty directory or an earlier report)")
    if out.is_dir():
        try:
            entries = list(os.scandir(out))
        except OSError as exc:
            _refuse(out, f"cannot be read: {exc.strerror}")
        if entries and not any((out / m).is_file() for m in REPORT_MARKERS):
            _refuse(out, f"is a non-empty directory that is not an nhstudy report (no {', '.join(REPORT_MARKERS)}); "
                         f"the report replaces the whole directory, so give a new or empty directory")
    parent = out.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        _refuse(out, f"its parent '{parent}' is not a directory")
    except OSError as exc:
        _refuse(out, f"its parent '{parent}' cannot be created: {exc.strerror}")
    if not parent.is_dir():
        _refuse(out, f"its parent '{parent}' is not a directory")
    if not os.access(parent, os.W_OK | os.X_OK):
        _refuse(out, f"its parent '{parent}' is not writable; a report is built beside the output directory and "
                     f"moved into place, so its parent must be writable")
    return out


@contextmanager
def _parent_lock(out_dir: Path):
    """An exclusive lock on ``.NAME.lock`` in the parent: creating staging folders, removing stale
    ones and swapping in happen one run at a time. The file is removed when released (a waiting
    run checks that the file it locked is still the one in place)."""
    if fcntl is None:  # pragma: no cover
        yield
        return
    path = out_dir.parent / f".{out_dir.name}.lock"
    while True:
        fd = os.open(path, os.O_CREAT | os.O_RDWR, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
            try:
                same = os.stat(path).st_ino == os.fstat(fd).st_ino
            except FileNotFoundError:
                same = False
        except BaseException:
            os.close(fd)
            raise
        if same:
            break
        os.close(fd)              # the holder removed it meanwhile: lock the new one
    try:
        yield
    finally:
        try:
            os.unlink(path)
        except OSError:
            pass
        os.close(fd)


def _lock_dir(path: Path, blocking: bool) -> int | None:
    """An fd holding an exclusive flock on the directory ``path``, or None if another process holds it."""
    fd = os.open(path, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | (0 if blocking else fcntl.LOCK_NB))
    except OSError as exc:
        os.close(fd)
        if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
            return None
        raise
    return fd


def _remove_stale(out_dir: Path) -> list:
    """Staging and old folders of ``out_dir`` that no live run holds (killed runs'): removed. A run
    killed between the two renames of its swap left the earlier report as ``.NAME.old-*`` and no
    ``NAME``: that report is put back first."""
    removed = []
    olds = [p for p in out_dir.parent.glob(f".{out_dir.name}.old-*") if p.is_dir() and not p.is_symlink()]
    if olds and not out_dir.exists() and not out_dir.is_symlink():
        newest = max(olds, key=lambda p: p.stat().st_mtime)
        os.rename(newest, out_dir)
    for prefix in (f".{out_dir.name}.staging-", f".{out_dir.name}.old-"):
        for p in out_dir.parent.glob(prefix + "*"):
            if not p.is_dir() or p.is_symlink() or p in map(Path, _held):
                continue
            if fcntl is not None and prefix.endswith("staging-"):
                fd = _lock_dir(p, blocking=False)
                if fd is None:
                    continue      # a live run's
                os.close(fd)
            shutil.rmtree(p, ignore_errors=True)
            removed.append(p)
    return removed


def staging_dir(out_dir: Path) -> Path:
    """A new staging folder beside ``out_dir``, held (locked) by this process until ``release``;
    stale ones of the same output directory are removed first."""
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    with _parent_lock(out_dir):
        _remove_stale(out_dir)
        staging = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.staging-", dir=out_dir.parent))
        if fcntl is not None:
            _held[str(staging)] = _lock_dir(staging, blocking=True)
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(staging, 0o777 & ~mask)          # mkdtemp makes it private; a report is an ordinary folder
    return staging


def release(staging: Path) -> None:
    """Let go of a staging folder (after it was swapped in or removed)."""
    fd = _held.pop(str(staging), None)
    if fd is not None:
        os.close(fd)


def swap_in(staging: Path, out_dir: Path):
    """Replace out_dir by staging with renames: the old report stays whole until the new one is."""
    staging, out_dir = Path(staging), Path(out_dir)
    with _parent_lock(out_dir):
        old = None
        if out_dir.is_symlink() or (out_dir.exists() and not out_dir.is_dir()):
            raise InputError([Problem(f"--out {out_dir}", "", "became a file or a symbolic link while the run was "
                                                              "going; the report was not written")])
        if out_dir.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.old-", dir=out_dir.parent))
            os.rmdir(old)
            os.rename(out_dir, old)
        try:
            os.rename(staging, out_dir)
        except OSError:
            if old is not None:
                os.rename(old, out_dir)
            raise
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    release(staging)
