"""Input errors that name the file, the YAML path, the line, what was found and what was expected."""
from __future__ import annotations

import difflib
import reprlib
from dataclasses import dataclass
from pathlib import Path

from .yaml_reader import MAX_FILE_BYTES, ReadError, read_yaml

__all__ = ["Problem", "InputError", "Problems", "load_yaml", "did_you_mean", "NHStudyError", "brief", "key_text",
           "MAX_FILE_BYTES"]


class NHStudyError(Exception):
    """Base class of nhstudy's own errors."""


@dataclass(frozen=True)
class Problem:
    file: str
    path: str          # YAML path such as "constraints.holonomic[0].expr"
    message: str       # what was found and what was expected
    line: int | None = None

    def __str__(self) -> str:
        where = f"{self.file}"
        if self.line is not None:
            where += f":{self.line}"
        if self.path:
            where += f": {self.path}"
        return f"{where}: {self.message}"


class InputError(NHStudyError):
    """One or more problems in input files; raised once, after collecting all of them."""

    def __init__(self, problems):
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


class Document:
    """A parsed YAML file that knows the line of each key."""

    def __init__(self, path: Path, data, lines):
        self.path = path
        self.data = data
        self._lines = lines

    def line(self, container, key):
        return self._lines.get(id(container), {}).get(key)

    def merge_lines(self, new, *sources):
        """Give the mapping ``new`` (built from ``sources``, later ones winning) their keys' lines."""
        lines = {}
        for s in sources:
            lines.update(self._lines.get(id(s), {}))
        self._lines[id(new)] = lines


def load_yaml(path, raw: bytes | None = None) -> Document:
    """Read a YAML file safely and within bounds (nhstudy.core.yaml_reader: no tags, no code, a capped
    size, nesting, alias expansion and number length, no duplicate keys), keeping line numbers.
    ``raw``: its bytes, already read by the caller (then the file is not opened again)."""
    path = Path(path)
    try:
        data, lines = read_yaml(path, raw)
    except ReadError as exc:
        raise InputError([Problem(str(path), "", message, line) for message, line in exc.items]) from None
    return Document(path, data, lines)


_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxtuple, _REPR.maxdict, _REPR.maxset = 3, 6, 6, 6, 6
_REPR.maxstring, _REPR.maxother, _REPR.maxlong = 120, 120, 60


def brief(value) -> str:
    """repr() of untrusted YAML data, bounded: aliases can make a small file a huge nested list, and
    a message must never cost more than its own length."""
    return _REPR.repr(value)


def key_text(key) -> str:
    """A mapping key as it appears in a YAML path: the name itself, or a bounded repr."""
    return key if isinstance(key, str) and len(key) <= 120 else brief(key)


def did_you_mean(word: str, choices) -> str:
    if not isinstance(word, (str, int, float)) or len(str(word)) > 100:
        return ""
    close = difflib.get_close_matches(str(word), [str(c) for c in choices], n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


class Problems:
    """Collects problems for one document; raise them all at once with :meth:`raise_if_any`."""

    def __init__(self, doc: Document):
        self.doc = doc
        self.items: list[Problem] = []

    MAX_MESSAGE = 2000

    def add(self, path: str, message: str, container=None, key=None, line=None):
        if container is not None:
            try:
                line = self.doc.line(container, key)
            except TypeError:          # an unhashable key (a list where a name belongs)
                line = None
        path, message = str(path), str(message)
        if len(path) > 200:
            path = path[:200] + "..."
        if len(message) > self.MAX_MESSAGE:
            message = message[:self.MAX_MESSAGE] + " ..."
        self.items.append(Problem(str(self.doc.path), path, message, line))

    def raise_if_any(self):
        if self.items:
            raise InputError(self.items)

    def check_keys(self, mapping: dict, path: str, allowed, required=()):
        for key in mapping:
            if key not in allowed:
                where = f"{path}.{key_text(key)}" if path else key_text(key)
                self.add(where, f"unknown key '{key_text(key)}'{did_you_mean(key, allowed)}; expected one of "
                                f"{', '.join(allowed)}", mapping, key)
        for key in required:
            if key not in mapping:
                self.add(path or "(top level)", f"required key '{key}' is missing")
