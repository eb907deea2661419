"""Cache entries on disk: JSON files named by the sha256 of their inputs, checked when read.

An entry ``<kind>-<key>.json`` is

    {"nhstudy_cache": FORMAT, "kind": ..., "key": ..., "inputs": {...}, "payload_sha256": ..., "payload": {...}}

where ``key`` is the sha256 of exactly ``inputs`` (the system file's content hash, the parameter
values, the formulations, nhstudy's version and a fingerprint of its code ...). Reading checks
that the file is a regular file of at most ``MAX_ENTRY_BYTES``, that it is JSON, that its header
is this format, kind and key, that its inputs are the caller's (so the content hash of the system
file stored inside is the file's now), and that the payload has the digest stored with it. An
entry that fails any of these is counted ``corrupt`` and ignored (the caller computes and
rewrites it). Writing is atomic: a temporary file in the same folder, then a rename (which
replaces a symbolic link planted at the entry's name, never follows it).
"""
from __future__ import annotations

import hashlib
import json
import os
import re
import stat
import tempfile
import time
from collections import Counter
from pathlib import Path

__all__ = ["read_entry", "write_entry", "entry_path", "key_of", "MAX_ENTRY_BYTES", "FORMAT", "stats",
           "DEFAULT_MAX_BYTES", "max_bytes", "parse_size", "entries", "evict", "clear"]

FORMAT = 2
MAX_ENTRY_BYTES = 256_000_000
DEFAULT_MAX_BYTES = 2 * 1024 ** 3      # NHSTUDY_CACHE_MAX: the whole cache, least recently used evicted
_ENTRY = re.compile(r"^([a-z_]{1,40})-([0-9a-f]{64})\.json$")
_UNITS = {"": 1, "b": 1, "k": 1000, "kb": 1000, "m": 1000 ** 2, "mb": 1000 ** 2, "g": 1000 ** 3, "gb": 1000 ** 3,
          "kib": 1024, "mib": 1024 ** 2, "gib": 1024 ** 3, "tib": 1024 ** 4, "t": 1000 ** 4, "tb": 1000 ** 4}
stats: Counter = Counter()


def key_of(inputs: dict) -> str:
    return hashlib.sha256(_canonical(inputs).encode()).hexdigest()


def _canonical(doc) -> str:
    return json.dumps(doc, sort_keys=True, separators=(",", ":"), default=str, allow_nan=True)


def entry_path(directory: Path, kind: str, key: str) -> Path:
    return Path(directory) / f"{kind}-{key}.json"


def read_entry(directory: Path, kind: str, inputs: dict):
    """The payload of the entry for ``inputs``, or None (missing, or ignored as corrupt)."""
    key = key_of(inputs)
    path = entry_path(directory, kind, key)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return None
    except OSError:
        stats["corrupt"] += 1
        return None
    try:
        if not stat.S_ISREG(st.st_mode) or st.st_size > MAX_ENTRY_BYTES:
            raise ValueError("not a regular file of a bounded size")
        with open(path, "rb") as fh:
            raw = fh.read(MAX_ENTRY_BYTES + 1)
        if len(raw) > MAX_ENTRY_BYTES:
            raise ValueError("too large")
        entry = json.loads(raw.decode("utf-8"))
        if not isinstance(entry, dict) or entry.get("nhstudy_cache") != FORMAT or entry.get("kind") != kind \
                or entry.get("key") != key or entry.get("inputs") != json.loads(_canonical(inputs)):
            raise ValueError("not the entry for these inputs")
        payload = entry.get("payload")
        if hashlib.sha256(_canonical(payload).encode()).hexdigest() != entry.get("payload_sha256"):
            raise ValueError("the payload does not have its digest")
        _touch(path)
        return payload
    except (ValueError, TypeError, RecursionError, UnicodeDecodeError, OSError, MemoryError):
        stats["corrupt"] += 1
        return None


def write_entry(directory: Path, kind: str, inputs: dict, payload) -> bool:
    """Store ``payload`` (JSON-able) for ``inputs``; False (and counted) when it cannot be written."""
    key = key_of(inputs)
    try:
        text = json.dumps({"nhstudy_cache": FORMAT, "kind": kind, "key": key, "inputs": json.loads(_canonical(inputs)),
                           "payload_sha256": hashlib.sha256(_canonical(payload).encode()).hexdigest(),
                           "payload": payload}, separators=(",", ":"), allow_nan=True)
    except (TypeError, ValueError, RecursionError):
        stats["unstorable"] += 1
        return False
    if len(text) > MAX_ENTRY_BYTES:
        stats["unstorable"] += 1
        return False
    directory = Path(directory)
    try:
        directory.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=".tmp-", suffix=".json")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(text)
            os.replace(tmp, entry_path(directory, kind, key))
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return True
    except OSError:     # read-only or full disk: the cache is an optimisation, never a failure
        stats["write_error"] += 1
        return False


# -- size limit: least recently used entries go first ------------------------------------------------
def _touch(path: Path) -> None:
    """Mark an entry used (its modification time is its last use: access times are often not kept)."""
    try:
        os.utime(path)
    except OSError:
        pass


def parse_size(text: str) -> int:
    """Bytes of a size such as ``2GiB``, ``500M`` or ``1000000``; ValueError otherwise."""
    m = re.fullmatch(r"\s*([0-9]{1,18}(?:\.[0-9]{1,18})?)\s*([A-Za-z]*)\s*", str(text))
    if not m or m.group(2).lower() not in _UNITS:
        raise ValueError(f"found {text!r}; expected a size such as 2GiB, 500MB or a number of bytes")
    return int(float(m.group(1)) * _UNITS[m.group(2).lower()])


def max_bytes() -> int:
    """The cache's size limit: ``$NHSTUDY_CACHE_MAX`` or 2 GiB. A value that is not a size is an
    input error (exit 2, with the forms accepted), not a default: a limit one set must hold."""
    raw = os.environ.get("NHSTUDY_CACHE_MAX", "")
    if not raw.strip():
        return DEFAULT_MAX_BYTES
    try:
        return parse_size(raw)
    except ValueError as exc:
        from ..core.errors import InputError, Problem
        raise InputError([Problem("NHSTUDY_CACHE_MAX", "", f"{exc} (units: {', '.join(sorted(set(_UNITS) - {''}))};"
                                  f" or unset it for the default, 2GiB)")]) from None


def entries(directory: Path) -> list:
    """[(path, kind, size, last used)] of the cache's entries (files of any other name are not ours)."""
    out = []
    try:
        with os.scandir(directory) as it:
            for e in it:
                m = _ENTRY.match(e.name)
                if m and e.is_file(follow_symlinks=False):
                    try:
                        st = e.stat(follow_symlinks=False)
                    except OSError:
                        continue
                    out.append((Path(e.path), m.group(1), st.st_size, st.st_mtime))
    except (FileNotFoundError, NotADirectoryError):
        return []
    return out


def evict(directory: Path, limit: int | None = None) -> int:
    """Remove least recently used entries until the cache is within ``limit`` bytes (default
    ``max_bytes()``), and temporary files of writes that never finished (older than an hour).
    Returns the number of entries removed."""
    limit = max_bytes() if limit is None else limit
    directory = Path(directory)
    try:
        for e in os.scandir(directory):
            if e.name.startswith(".tmp-") and e.is_file(follow_symlinks=False) \
                    and time.time() - e.stat(follow_symlinks=False).st_mtime > 3600:
                Path(e.path).unlink(missing_ok=True)
    except OSError:
        pass
    found = sorted(entries(directory), key=lambda e: e[3])
    total = sum(e[2] for e in found)
    removed = 0
    for path, _, size, _ in found:
        if total <= limit:
            break
        try:
            path.unlink()
        except OSError:
            continue
        total -= size
        removed += 1
    stats["evicted"] += removed
    return removed


def clear(directory: Path, kind: str | None = None) -> tuple:
    """Remove every entry (of ``kind``); (entries removed, bytes freed)."""
    n = freed = 0
    for path, k, size, _ in entries(directory):
        if kind is None or k == kind:
            try:
                path.unlink()
            except OSError:
                continue
            n += 1
            freed += size
    return n, freed
