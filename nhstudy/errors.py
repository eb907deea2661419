"""Input errors that name the file, the YAML path, the line, what was found and what was expected."""
from __future__ import annotations

import difflib
from dataclasses import dataclass
from pathlib import Path

import yaml

__all__ = ["Problem", "InputError", "Problems", "load_yaml", "did_you_mean", "NHStudyError"]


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


class _LineLoader(yaml.SafeLoader):
    """SafeLoader that remembers the line of every mapping key and sequence item."""


def _construct_mapping(loader, node, deep=False):
    mapping = {}
    lines = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if isinstance(key, (list, dict)):
            raise yaml.constructor.ConstructorError(None, None, "a mapping key must be a plain value",
                                                    key_node.start_mark)
        mapping[key] = loader.construct_object(value_node, deep=True)
        lines[key] = key_node.start_mark.line + 1
    loader._lines[id(mapping)] = lines
    return mapping


def _construct_sequence(loader, node, deep=False):
    seq = [loader.construct_object(child, deep=True) for child in node.value]
    loader._lines[id(seq)] = {i: child.start_mark.line + 1 for i, child in enumerate(node.value)}
    return seq


_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)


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


MAX_FILE_BYTES = 2_000_000


def load_yaml(path) -> Document:
    """Read a YAML file safely (no tags, no code), keeping line numbers."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise InputError([Problem(str(path), "", "file not found")]) from None
    except OSError as exc:
        raise InputError([Problem(str(path), "", f"cannot be read: {exc.strerror}")]) from None
    if len(raw) > MAX_FILE_BYTES:
        raise InputError([Problem(str(path), "", f"file of {len(raw)} bytes is larger than the limit "
                                                 f"{MAX_FILE_BYTES}")])
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError([Problem(str(path), "", "is not UTF-8 text")]) from None
    loader = _LineLoader(text)
    loader._lines = {}
    try:
        data = loader.get_single_data()
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = mark.line + 1 if mark is not None else None
        msg = getattr(exc, "problem", None) or str(exc)
        raise InputError([Problem(str(path), "", f"is not valid YAML: {msg}", line)]) from None
    finally:
        loader.dispose()
    return Document(path, data, loader._lines)


def did_you_mean(word: str, choices) -> str:
    close = difflib.get_close_matches(str(word), list(choices), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


class Problems:
    """Collects problems for one document; raise them all at once with :meth:`raise_if_any`."""

    def __init__(self, doc: Document):
        self.doc = doc
        self.items: list[Problem] = []

    def add(self, path: str, message: str, container=None, key=None, line=None):
        if container is not None:
            line = self.doc.line(container, key)
        self.items.append(Problem(str(self.doc.path), path, message, line))

    def raise_if_any(self):
        if self.items:
            raise InputError(self.items)

    def check_keys(self, mapping: dict, path: str, allowed, required=()):
        for key in mapping:
            if key not in allowed:
                where = f"{path}.{key}" if path else str(key)
                self.add(where, f"unknown key '{key}'{did_you_mean(key, allowed)}; expected one of "
                                f"{', '.join(allowed)}", mapping, key)
        for key in required:
            if key not in mapping:
                self.add(path or "(top level)", f"required key '{key}' is missing")
