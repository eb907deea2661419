"""Shared pieces of the fuzzing suite: hypothesis strategies that mutate the bundled systems,
studies, assignments and test submissions, generate expressions and hostile values, and the property every command must keep:

    it ends (within its --time-limit) with exit 0, 1 or 2, and never with a traceback or an
    internal error (exit 3).

A failing input is saved to ``tests/fuzz_corpus/found/`` (or ``$NHSTUDY_FUZZ_FOUND``) before the test
fails, so that it can be classified and added to the corpus, which is replayed on every run.
"""
from __future__ import annotations

import copy
import hashlib
import os
from pathlib import Path

import yaml
from click.testing import CliRunner
from hypothesis import strategies as st

from nhstudy.cli.commands import main

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT / "tests" / "fuzz_corpus"
FOUND = Path(os.environ.get("NHSTUDY_FUZZ_FOUND", CORPUS / "found"))
ALLOWED = (0, 1, 2)
TIME_LIMIT = "20"

SYSTEMS = ("knife_edge", "rolling_disk", "cart_pendulum", "pseudo_rigid_disc", "rolling_coin_bodies")
STUDIES = ("knife_edge", "rolling_disk", "cart_pendulum")
ASSIGNMENTS = ("knife_edge", "cart_pendulum", "rolling_coin")
SUBMISSIONS = ROOT / "tests" / "submissions"      # <assignment>/<name>.yaml: correct, mistaken, hostile


def invoke(*args):
    """The command line, in this process: what escapes the error boundary fails the test."""
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


def save(files, label):
    """Keep the inputs of a failure for the corpus; returns where they went."""
    FOUND.mkdir(parents=True, exist_ok=True)
    out = []
    for f in files:
        data = Path(f).read_bytes()
        dest = FOUND / f"{label}-{hashlib.sha256(data).hexdigest()[:12]}{Path(f).suffix or '.yaml'}"
        dest.write_bytes(data)
        out.append(dest)
    return out


def run_and_check(args, files, label):
    """Run ``nhstudy ARGS``; the property: exit 0, 1 or 2, no traceback, no internal error."""
    try:
        result = invoke(*args)
    except BaseException:
        save(files, label)
        raise
    output = result.output
    try:
        from hypothesis import event
        event(f"{args[0]} exit {result.exit_code}")
    except Exception:  # noqa: BLE001 - outside a hypothesis test
        pass
    ok = result.exit_code in ALLOWED and "Traceback" not in output and "internal error" not in output
    if not ok:
        kept = save(files, label)
        raise AssertionError(f"nhstudy {' '.join(map(str, args))} exited {result.exit_code} (inputs kept in "
                             f"{', '.join(map(str, kept))}):\n{output[-3000:]}")
    return result


# -- the bundled files as data ---------------------------------------------------------------------
def bundled(kind: str, name: str):
    path = ROOT / kind / f"{name}.yaml"
    data = yaml.safe_load(path.read_text())
    if kind in ("studies", "assignments") and isinstance(data.get("system"), str):
        data["system"] = str((path.parent / data["system"]).resolve()) if "/" in data["system"] else data["system"]
    return data


def dump(data) -> str:
    return yaml.safe_dump(data, allow_unicode=True, sort_keys=False, width=10_000)


# -- values, names and expressions ----------------------------------------------------------------
NAMES = ["x", "y", "phi", "theta", "m", "J", "g", "t", "pi", "dot", "I", "E", "p_x", "lambda_no_side_slip",
         "lambda_contact", "w_N_z", "zz", "__class__", "sin", "𝐭", "x1"]

NUMBERS = st.one_of(
    st.integers(min_value=-10, max_value=10),
    st.sampled_from([0, 1, -1, 2**62, 10**15, 10**16, float("nan"), float("inf"), float("-inf"), 1e308, -1e308,
                     5e-324, 1e-300, 0.5, 1e300]),
    st.floats(allow_nan=True, allow_infinity=True),
)


def _number_text(v) -> str:
    return repr(v) if isinstance(v, float) else str(v)


def expressions(names=("x", "y", "m", "g")):
    """Expression text of the language, and beyond it: huge numbers, powers, deep nesting, unknown
    functions and names, unicode, operators that are not allowed."""
    atom = st.one_of(
        st.sampled_from(list(names) + NAMES),
        st.sampled_from([f"dot({n})" for n in names] + ["dot(m)", "dot(zz)", "dot(x, y)"]),
        NUMBERS.map(_number_text),
        st.sampled_from(["1e308", "9**9**9", "2**4096", "(-1)**(1/2)", "sqrt(-1)", "log(0)", "1/0", "exp(exp(exp(10)))",
                         "10**15", "0.1", "x/(x - x)", "__import__('os')", "x.y", "x[0]", "lambda: 0", "𝐭"]),
    )

    def grow(inner):
        return st.one_of(
            st.tuples(inner, st.sampled_from(["+", "-", "*", "/", "**", "//", "%", "@"]), inner)
            .map(lambda p: f"({p[0]}){p[1]}({p[2]})"),
            st.tuples(st.sampled_from(["sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "exp",
                                       "log", "sqrt", "Abs", "sign", "foo", "eval"]), inner)
            .map(lambda p: f"{p[0]}({p[1]})"),
            st.tuples(inner, inner).map(lambda p: f"atan2({p[0]}, {p[1]})"),
            inner.map(lambda e: f"-({e})"),
            st.tuples(inner, st.integers(min_value=-70, max_value=70)).map(lambda p: f"({p[0]})**{p[1]}"),
            st.tuples(inner, st.integers(min_value=1, max_value=160))
            .map(lambda p: "sin(" * p[1] + p[0] + ")" * p[1]),
        )
    return st.recursive(atom, grow, max_leaves=12)


HOSTILE = st.one_of(
    NUMBERS,
    st.sampled_from([None, True, False, "", " ", "x", "dot(x)", "p_x", "lambda_no_side_slip", "t", "pi", "𝐭",
                     "\x00", "a\tb", "1.0e12", "DOP853", "BDF", "nhrattle", "projection", "zz" * 3000]),
    st.lists(st.sampled_from(["x", "y", 1, None, "dot(x)"]), max_size=3),
    st.lists(st.lists(st.sampled_from(["x", 0]), max_size=2), max_size=2),
    st.dictionaries(st.sampled_from(["value", "name", "expr", "x", "from", "to", "num"]),
                    st.one_of(st.integers(), st.text(max_size=5)), max_size=3),
    st.text(max_size=30),
    st.integers(min_value=-10**25, max_value=10**25),
    expressions(),
)
KEYS = st.sampled_from(["", "x", "name", "value", "dot(x)", "p_x", "unknown_key", "system", "kinetic", 7, None, True])


def _slots(data):
    """Every (container, key) in a YAML tree."""
    out, stack = [], [data]
    while stack:
        c = stack.pop()
        items = c.items() if isinstance(c, dict) else enumerate(c) if isinstance(c, list) else ()
        for k, v in items:
            out.append((c, k))
            if isinstance(v, (dict, list)):
                stack.append(v)
    return out


@st.composite
def mutated(draw, data, max_mutations=3):
    """``data`` (a system or study as YAML data) with a few mutations: a value replaced by a hostile
    one, a key renamed, removed or added, a value wrapped in a list, an item repeated."""
    data = copy.deepcopy(data)
    for _ in range(draw(st.integers(min_value=1, max_value=max_mutations))):
        slots = _slots(data)
        if not slots:
            break
        container, key = slots[draw(st.integers(min_value=0, max_value=len(slots) - 1))]
        op = draw(st.sampled_from(["replace", "replace", "replace", "delete", "rename", "add", "wrap", "repeat"]))
        if op == "replace":
            container[key] = draw(HOSTILE)
        elif op == "delete":
            del container[key]
        elif op == "rename" and isinstance(container, dict):
            new = draw(KEYS)
            container[new] = container.pop(key)
        elif op == "add" and isinstance(container, dict):
            container[draw(KEYS)] = draw(HOSTILE)
        elif op == "wrap":
            container[key] = [container[key]]
        elif op == "repeat" and isinstance(container, list):
            container.append(copy.deepcopy(container[key]))
    return data


@st.composite
def byte_mutated(draw, text: str):
    """The bytes of a file with a few random edits: bytes inserted (control characters, invalid
    UTF-8, YAML syntax), deleted or replaced, lines repeated."""
    raw = bytearray(text.encode("utf-8"))
    for _ in range(draw(st.integers(min_value=1, max_value=4))):
        if not raw:
            break
        i = draw(st.integers(min_value=0, max_value=len(raw) - 1))
        op = draw(st.sampled_from(["insert", "delete", "replace", "line"]))
        chunk = draw(st.one_of(st.binary(min_size=1, max_size=4),
                               st.sampled_from([b"\x00", b"\x07", b"\xff\xfe", b"&a ", b"*a", b"!!int ", b"!!set ",
                                                b"[", b"]", b"{", b": ", b"- ", b"\n  ", b"'", b'"', b"9" * 400,
                                                b"\xf0\x9d\x90\xad", b"<<: *a", b"? "])))
        if op == "insert":
            raw[i:i] = chunk
        elif op == "delete":
            del raw[i:i + draw(st.integers(min_value=1, max_value=8))]
        elif op == "replace":
            raw[i:i + len(chunk)] = chunk
        else:
            start = raw.rfind(b"\n", 0, i) + 1
            end = raw.find(b"\n", i)
            end = len(raw) if end < 0 else end
            raw[end:end] = b"\n" + raw[start:end]
    return bytes(raw)
