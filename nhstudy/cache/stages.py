"""Stage results of ``nhstudy run`` from the cache: a re-run of an unchanged study does no symbolic
or numeric work, and an edit re-does only what it touches.

Every stage result is stored under a key of exactly its inputs:

* what every stage reads: the system file's content (sha256), the parameter values at which the
  study runs, nhstudy's version and a fingerprint of the whole package's code;
* the study entry the stage reads (a simulation, a solution, one equilibria entry, one claim), as
  data (``fingerprint``), and for a simulation its initial state;
* the content (sha256) of every other file the entry reads (``files_read``: a claim's
  ``matches: {system: FILE}``);
* the keys of the stages it reads: a claim reads the simulations, the equilibria entries and the
  sweeps, so their keys are part of its key (editing one simulation re-integrates that simulation
  and re-checks the claims; editing one claim re-checks that claim only).

The stored values are data (nhstudy.cache.codec: numbers, strings, arrays, expressions), never
code; a corrupt entry is ignored and rewritten (nhstudy.cache.store). Figures are drawn again from
the stored data (only when the report formats need them).

``StageCache`` counts what each run reused; the progress display and ``provenance.reused`` of
results.json say it.
"""
from __future__ import annotations

import base64
import dataclasses
import hashlib
import json
import math
import os
import re
from collections import Counter
from pathlib import Path

import numpy as np
import sympy as sp

from . import lookup, stats

__all__ = ["StageCache", "through", "through_figures", "fingerprint", "digest", "files_read", "WHOLE_PACKAGE"]

WHOLE_PACKAGE = (".",)          # code_fingerprint of every .py file of nhstudy
_LEAVE_OUT = {"line"}           # fields of a spec that locate it in the file, not what it computes


def fingerprint(value):
    """``value`` as canonical JSON data: dataclasses as their fields (less the line they were read
    from), expressions by their structure (``srepr``), arrays as lists, non-finite floats as text."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {"__type__": type(value).__name__,
                **{f.name: fingerprint(getattr(value, f.name)) for f in dataclasses.fields(value)
                   if f.name not in _LEAVE_OUT}}
    if isinstance(value, dict):
        return {str(fingerprint(k)) if not isinstance(k, str) else k: fingerprint(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [fingerprint(v) for v in value]
    if isinstance(value, (set, frozenset)):
        return sorted((fingerprint(v) for v in value), key=repr)
    if isinstance(value, np.ndarray):
        return fingerprint(value.tolist())
    if isinstance(value, np.generic):
        return fingerprint(value.item())
    if isinstance(value, bool) or value is None or isinstance(value, (int, str)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else repr(value)
    if isinstance(value, sp.Basic):
        return {"__expr__": sp.srepr(value)}
    return {"__repr__": f"{type(value).__name__}:{value!r}"}


def files_read(value, _depth=0) -> dict:
    """{path: sha256} of every object read from a file (a dataclass with ``path`` and ``sha256``: a
    Model) in ``value``, a parsed study entry: a stage that reads another system file (a claim's
    ``matches: {system: …}``) has that file's content in its key, not only its name."""
    out = {}
    if _depth > 32:
        return out
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        names = {f.name for f in dataclasses.fields(value)}
        if {"path", "sha256"} <= names:
            return {str(value.path): value.sha256}
        value = [getattr(value, n) for n in names]
    if isinstance(value, dict):
        value = list(value.values())
    if isinstance(value, (list, tuple)):
        for v in value:
            out.update(files_read(v, _depth + 1))
    return out


def digest(value) -> str:
    return hashlib.sha256(json.dumps(fingerprint(value), sort_keys=True, separators=(",", ":")).encode()).hexdigest()


class StageCache:
    """The stage results of one run: ``get(kind, name, compute, **fields)`` returns ``compute()`` or
    the stored result for exactly these inputs, and remembers the key (``key(kind, name)``), so
    that stages reading this one can name it among their inputs."""

    def __init__(self, study):
        model = study.model
        # the backend too: its values agree to roundoff, but a result (and its timing) is the one
        # computed by the backend the run names (NHSTUDY_BACKEND, as the whole-run replay keys it)
        self.base = {"system_sha256": model.sha256, "parameters": fingerprint(model.parameter_values),
                     "backend": os.environ.get("NHSTUDY_BACKEND") or None}
        self.keys: dict = {}
        self.unstored: set = set()      # results not in the cache (computed again next time)
        self.reused: Counter = Counter()
        self.computed: Counter = Counter()

    def get(self, kind: str, name: str, compute, *, keep=None, depends=(), **fields):
        """(``compute()`` or the stored result, whether it was reused). ``keep(result)`` false: not
        stored (a result that depends on the machine, e.g. one stopped by a time limit).
        ``depends``: the (kind, name) of the stage results this one reads; when one of them is
        not stored, neither is this (its key would not tell the two apart)."""
        inputs = {**self.base, **{k: fingerprint(v) for k, v in fields.items()}}
        self.keys[(kind, name)] = digest(inputs)
        if any(tuple(d) in self.unstored for d in depends):
            keep = _never
        try:
            value, how = lookup(f"stage_{kind}", compute, code=WHOLE_PACKAGE, keep=keep, **inputs)
        except BaseException:
            self.unstored.add((kind, name))
            raise
        if how == "unstored":
            self.unstored.add((kind, name))
        (self.reused if how == "hit" else self.computed)[kind] += 1
        return value, how == "hit"

    def figures(self, kind: str, name: str, draw, out_dir, *, depends=None, **fields) -> list:
        """The figure records ``draw()`` returns (files written under ``out_dir``), or, for the same
        inputs, the stored files written there again without drawing. ``fields`` are the inputs of
        the drawing (e.g. the key of the stage result it draws); ``depends`` the (kind, name) of the
        stage results drawn (default: the stage ``kind`` of this ``name``), so that the figures of
        a result that was not stored are not stored either."""
        depends = [(kind, name)] if depends is None else depends
        out_dir = Path(out_dir)

        def compute():
            records = draw()
            files = {}
            for rec in records:
                for role in ("svg", "png"):
                    rel = rec.get(role)
                    if rel and _FIGURE_FILE.match(rel) and (out_dir / rel).is_file():
                        data = (out_dir / rel).read_bytes()
                        files[rel] = data.decode("utf-8") if role == "svg" else base64.b64encode(data).decode()
            return {"records": records, "files": files}

        got, hit = self.get(f"figures_{kind}", name, compute, depends=depends, **fields)
        if hit:
            try:
                _write_figures(got, out_dir)
            except ValueError:           # a damaged entry (its digest held): drawn again
                stats["corrupt"] += 1
                return list(draw())
        return list(got["records"])

    def key(self, kind: str, name: str) -> str | None:
        return self.keys.get((kind, name))

    def keys_of(self, kind: str) -> dict:
        return {n: k for (kd, n), k in sorted(self.keys.items()) if kd == kind}

    def record(self) -> dict:
        """``provenance.reused``: per stage kind, how many results came from the cache."""
        kinds = sorted(set(self.reused) | set(self.computed))
        return {k: {"reused": self.reused[k], "computed": self.computed[k]} for k in kinds}

    def summary(self) -> str | None:
        if not self.reused:
            return None
        reused, total = Counter(), Counter()
        for k in set(self.reused) | set(self.computed):
            group = "figures" if k.startswith("figures_") else k
            reused[group] += self.reused[k]
            total[group] += self.reused[k] + self.computed[k]
        parts = [f"{reused[k]} of {total[k]} {_plural(k)}" for k in sorted(reused) if reused[k]]
        return "reused from the cache: " + ", ".join(parts)


_FIGURE_FILE = re.compile(r"^figures/[A-Za-z0-9_][A-Za-z0-9_.\-]{0,150}\.(svg|png)$")


def _write_figures(got, out_dir: Path) -> None:
    """Write stored figure files into ``out_dir``: only names of the form figures/NAME.svg|png (a
    stored entry never names a file outside the report's figures folder), an SVG as the allow-list
    of nhstudy.core.svgsafe keeps it (a stored figure is data: no script or outside reference is
    written back, whatever the entry holds); ValueError for an entry that is neither."""
    from ..core.svgsafe import clean_svg
    files = got.get("files") if isinstance(got, dict) else None
    if not isinstance(files, dict) or not isinstance(got.get("records"), list):
        raise ValueError("a figure entry without its records and files")
    for rel, text in files.items():
        if not (isinstance(rel, str) and _FIGURE_FILE.match(rel) and isinstance(text, str)):
            raise ValueError(f"a figure entry names {rel!r}, not a file of the figures folder")
    for rec in got["records"]:
        if not isinstance(rec, dict) or any(rec.get(role) is not None and not (
                isinstance(rec[role], str) and _FIGURE_FILE.match(rec[role])) for role in ("svg", "png")):
            raise ValueError("a figure record names a file outside the figures folder")
    data = {rel: clean_svg(text).encode("utf-8") if rel.endswith(".svg") else base64.b64decode(text, validate=True)
            for rel, text in files.items()}
    (out_dir / "figures").mkdir(parents=True, exist_ok=True)
    for rel, content in data.items():
        (out_dir / rel).write_bytes(content)


def _never(value) -> bool:
    return False


def through(stages, kind: str, name: str, compute, **fields):
    """``stages.get(...)``, or ``(compute(), False)`` without a stage cache (library use, tests)."""
    if stages is None:
        return compute(), False
    return stages.get(kind, name, compute, **fields)


def through_figures(stages, kind: str, name: str, draw, out_dir, *, depends=None, **fields) -> list:
    """``stages.figures(...)``, or ``draw()`` without a stage cache."""
    if stages is None:
        return list(draw())
    return stages.figures(kind, name, draw, out_dir, depends=depends, **fields)


_PLURALS = {"simulation": "simulations", "solution": "solutions", "formulations": "formulation comparisons",
            "symmetries": "symmetry checks", "equilibria": "equilibria entries", "claim": "claims",
            "equations": "equation records", "figures": "figure sets"}


def _plural(kind):
    return _PLURALS.get(kind, kind)
