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
import stat
import tempfile
from collections import Counter
from pathlib import Path

__all__ = ["read_entry", "write_entry", "entry_path", "key_of", "MAX_ENTRY_BYTES", "FORMAT", "stats"]

FORMAT = 2
MAX_ENTRY_BYTES = 256_000_000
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
