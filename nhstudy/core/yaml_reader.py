"""Reading untrusted YAML with bounds: size, nesting, aliases, numbers, tags, duplicate keys.

``read_yaml(path) -> (data, lines)`` or :class:`ReadError` (a message and the line where known);
``nhstudy.core.errors.load_yaml`` turns that into a located :class:`~nhstudy.core.errors.InputError`.

What a file may not do (each is refused with its line, before anything else reads the data):

* be larger than ``MAX_FILE_BYTES``, or not be a regular file (checked before it is read, and the
  read itself stops there: a 5 GB file or ``/dev/zero`` costs nothing);
* contain control characters or surrogates (raw, or written as escapes in a quoted string) or
  invalid UTF-8;
* nest collections deeper than ``MAX_NESTING`` (the composer would recurse);
* expand aliases into more than ``MAX_ALIAS_NODES`` nodes beyond those written (a billion laughs),
  or make an alias refer to itself;
* write an integer of more than ``MAX_INT_DIGITS`` digits, or any number of more than
  ``MAX_NUMBER_CHARS`` characters (Python's int/str conversion limit, float overflow);
* carry an explicit tag (``!!python/...``, ``!!int``, ``!!set`` ...): plain YAML only;
* repeat a key of a mapping (the last one would silently win).
"""
from __future__ import annotations

import os
import stat
from pathlib import Path

import yaml

__all__ = ["ReadError", "read_yaml", "number_hint", "MAX_FILE_BYTES", "MAX_NESTING", "MAX_ALIAS_NODES", "MAX_INT_DIGITS",
           "MAX_NUMBER_CHARS"]

MAX_FILE_BYTES = 2_000_000
MAX_NESTING = 64
MAX_ALIAS_NODES = 100_000
MAX_INT_DIGITS = 18
MAX_NUMBER_CHARS = 100


class ReadError(Exception):
    """A file that cannot be read as plain YAML within the limits: ``items`` [(message, line or None)]."""

    def __init__(self, message: str, line: int | None = None, more=()):
        super().__init__(message)
        self.items = [(message, line), *more]


def _line(mark):
    return mark.line + 1 if mark is not None else None


class _Loader(yaml.SafeLoader):
    """SafeLoader that bounds nesting, refuses tags and duplicate keys, and remembers lines."""

    def __init__(self, text):
        super().__init__(text)
        self._lines = {}
        self._depth = 0
        self._duplicates = []

    def compose_node(self, parent, index):
        event = self.peek_event()
        tag = getattr(event, "tag", None)
        if tag is not None and tag != "!":
            tag = tag.replace("tag:yaml.org,2002:", "!!")
            raise ReadError(f"is not valid YAML: the explicit tag '{tag[:60]}' is not allowed (nhstudy reads plain "
                            f"YAML only and could not determine a constructor for the tag); write the value "
                            f"without it", _line(event.start_mark))
        self._depth += 1
        try:
            if self._depth > MAX_NESTING:
                raise ReadError(f"nested deeper than {MAX_NESTING} levels; expected a shallower structure",
                                _line(event.start_mark))
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _construct_mapping(loader, node, deep=False):
    mapping, lines = {}, {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        line = _line(key_node.start_mark)
        try:
            hash(key)
        except TypeError:
            raise ReadError("a mapping key must be a plain value (a name or a number), not a list or a "
                            "mapping", line) from None
        if isinstance(key, (list, dict)):
            raise ReadError("a mapping key must be a plain value", line)
        if key in mapping:
            loader._duplicates.append((key, lines[key], line))
        mapping[key] = loader.construct_object(value_node, deep=True)
        lines[key] = line
    loader._lines[id(mapping)] = lines
    return mapping


def _construct_sequence(loader, node, deep=False):
    seq = [loader.construct_object(child, deep=True) for child in node.value]
    loader._lines[id(seq)] = {i: _line(child.start_mark) for i, child in enumerate(node.value)}
    return seq


def _number(constructor):
    def construct(loader, node):
        text = str(node.value)
        digits = sum(ch.isdigit() for ch in text)
        if constructor is yaml.SafeLoader.construct_yaml_int and digits > MAX_INT_DIGITS:
            raise ReadError(f"found an integer of {digits} digits; expected at most {MAX_INT_DIGITS} (write a "
                            f"large number as a float, such as 1.0e+30)", _line(node.start_mark))
        if len(text) > MAX_NUMBER_CHARS:
            raise ReadError(f"found a number of {len(text)} characters; expected at most {MAX_NUMBER_CHARS}",
                            _line(node.start_mark))
        try:
            return constructor(loader, node)
        except (ValueError, OverflowError) as exc:
            raise ReadError(f"{text[:40]!r} cannot be read as a number: {exc}", _line(node.start_mark)) from None
    return construct


_CONTROL = {c for c in range(32) if chr(c) not in "\t\n\r"} | {127}


def _construct_str(loader, node):
    """A string may not carry a control character, even written as an escape ("\\0", "\\x07"), nor a
    surrogate ("\\ud800": half of a UTF-16 pair, not a character; no file or report can hold it)."""
    value = loader.construct_scalar(node)
    bad = next((ch for ch in value if ord(ch) in _CONTROL), None)
    if bad is not None:
        raise ReadError(f"a string contains the control character U+{ord(bad):04X}; expected printable text",
                        _line(node.start_mark))
    bad = next((ch for ch in value if 0xD800 <= ord(ch) <= 0xDFFF), None)
    if bad is not None:
        raise ReadError(f"a string contains the surrogate U+{ord(bad):04X} (written as an escape: half of a UTF-16 "
                        f"pair, not a character); expected text, with a character beyond U+FFFF written as "
                        f"itself or as \"\\U0001F600\"", _line(node.start_mark))
    return value


_Loader.add_constructor("tag:yaml.org,2002:str", _construct_str)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)
_Loader.add_constructor("tag:yaml.org,2002:int", _number(yaml.SafeLoader.construct_yaml_int))
_Loader.add_constructor("tag:yaml.org,2002:float", _number(yaml.SafeLoader.construct_yaml_float))


def _check_aliases(root):
    """The size of the tree with every alias expanded, without expanding it: refuse more than
    MAX_ALIAS_NODES nodes beyond the distinct ones, and an alias inside its own anchor."""
    size, active = {}, set()
    stack = [(root, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        children = []
        if isinstance(node, yaml.SequenceNode):
            children = node.value
        elif isinstance(node, yaml.MappingNode):
            children = [n for pair in node.value for n in pair]
        if done:
            active.discard(key)
            size[key] = 1 + sum(size[id(c)] for c in children)
            continue
        if key in size:
            continue
        if key in active:
            raise ReadError("an alias refers to the anchor it is inside (a recursive structure); expected "
                            "plain data", _line(node.start_mark))
        active.add(key)
        stack.append((node, True))
        for c in children:
            if id(c) in active:
                raise ReadError("an alias refers to the anchor it is inside (a recursive structure); "
                                "expected plain data", _line(c.start_mark))
            if id(c) not in size:
                stack.append((c, False))
    total, distinct = size[id(root)], len(size)
    if total - distinct > MAX_ALIAS_NODES:
        raise ReadError(f"its aliases expand to {total} nodes from {distinct} written (the limit is "
                        f"{MAX_ALIAS_NODES} more than written); expected plain data", None)


def _read_bytes(path: Path) -> bytes:
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise ReadError("file not found") from None
    except OSError as exc:
        raise ReadError(f"cannot be read: {exc.strerror}") from None
    if not stat.S_ISREG(st.st_mode):
        kind = "a directory" if stat.S_ISDIR(st.st_mode) else "not a regular file"
        raise ReadError(f"is {kind}; expected a YAML file")
    if st.st_size > MAX_FILE_BYTES:
        raise ReadError(f"file of {st.st_size} bytes is larger than the limit {MAX_FILE_BYTES}")
    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise ReadError(f"cannot be read: {exc.strerror}") from None
    if len(raw) > MAX_FILE_BYTES:
        raise ReadError(f"file of more than {MAX_FILE_BYTES} bytes is larger than the limit {MAX_FILE_BYTES}")
    return raw


def read_yaml(path, raw: bytes | None = None):
    """(data, lines): the file's data and {id(container): {key: line}}; or ReadError. ``raw``: the
    file's bytes when the caller has read them itself (within its own, stricter limits)."""
    raw = _read_bytes(Path(path)) if raw is None else raw
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        raise ReadError("is not UTF-8 text", line) from None
    loader = None
    try:
        loader = _Loader(text)
        node = loader.get_single_node()
        if node is None:
            return None, {}
        _check_aliases(node)
        data = loader.construct_document(node)
    except yaml.reader.ReaderError as exc:
        line = text[:exc.position].count("\n") + 1 if isinstance(exc.position, int) else None
        ch = exc.character
        code = ord(ch) if isinstance(ch, str) else ch if isinstance(ch, int) else None
        what = f"U+{code:04X}" if code is not None else "a control character"
        raise ReadError(f"contains the control character {what}; expected printable text (quote it as an escape "
                        f"such as \"\\t\" if it is meant)", line) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        msg = getattr(exc, "problem", None) or str(exc)
        raise ReadError(f"is not valid YAML: {msg}", _line(mark)) from None
    except RecursionError:
        raise ReadError(f"is not valid YAML: nested too deeply (the limit is {MAX_NESTING} levels)") from None
    finally:
        if loader is not None:
            loader.dispose()
    if loader._duplicates:
        items = [(f"the key {str(key)[:60]!r} appears twice in one mapping (first at line {first}); YAML "
                  f"would keep only the last: remove one", line) for key, first, line in loader._duplicates[:50]]
        raise ReadError(*items[0], more=items[1:])
    return data, loader._lines


def number_hint(value) -> str:
    """For a message about a value that should be a number: YAML 1.1 reads 1.0e12 (no sign in the
    exponent) as text, so say so when the text is a number."""
    if isinstance(value, str) and len(value) < 40:
        try:
            float(value)
        except ValueError:
            return ""
        return f" (YAML reads {value} as text: write the exponent with a sign, such as 1.0e+12)"
    return ""
