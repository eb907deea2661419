"""Each student's own numbers, drawn reproducibly from the student id.

    variants:
      seed: mech2-2026                       # optional; default: the assignment file's name
      parameters:
        m: [1, 2, 3]                         # a list of values
        alpha: {from: 0.1, to: 0.5, step: 0.1}   # or a grid, both ends included

Every parameter is drawn on its own: value index = sha256(seed, parameter, student id) mod the
number of values. The same id always gets the same numbers (on every machine, in every Python),
and adding a parameter to the list does not change the others.
"""
from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field
from decimal import Decimal

from ..core.errors import did_you_mean

__all__ = ["Variants", "parse_variants", "MAX_VALUES"]

MAX_VALUES = 1000


@dataclass(frozen=True)
class Variants:
    seed: str
    choices: dict = field(default_factory=dict)    # parameter -> tuple of values, in file order

    def for_student(self, student: str) -> dict:
        out = {}
        for name, values in self.choices.items():
            digest = hashlib.sha256(f"{self.seed}\0{name}\0{student}".encode("utf-8")).digest()
            out[name] = values[int.from_bytes(digest[:8], "big") % len(values)]
        return out

    @property
    def count(self) -> int:
        return math.prod(len(v) for v in self.choices.values()) if self.choices else 1


def _number(v) -> bool:
    return not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(v)


def _grid(P, spec, where, container, key):
    P.check_keys(spec, where, ("from", "to", "step"), required=("from", "to", "step"))
    a, b, h = spec.get("from"), spec.get("to"), spec.get("step")
    if not all(_number(v) for v in (a, b, h)):
        P.add(where, f"found {spec!r}; expected numbers {{from: 0.1, to: 0.5, step: 0.1}}", container, key)
        return None
    if h <= 0 or b < a:
        P.add(where, f"found from {a}, to {b}, step {h}; expected from <= to and a positive step", container, key)
        return None
    span = (b - a) / h               # inf when the grid has more values than a float can count
    if not span < MAX_VALUES:
        many = f"{span + 1:.3g}" if math.isfinite(span) else "more than 1.0e+308"
        P.add(where, f"from {a}, to {b}, step {h} gives {many} values; expected at most {MAX_VALUES} (a larger "
                     f"step or a shorter range)", container, key)
        return None
    count = int(math.floor(span + 1e-9)) + 1
    # decimal arithmetic: 0.1 + 2*0.1 is 0.3, not 0.30000000000000004
    da, dh = Decimal(repr(float(a))), Decimal(repr(float(h)))
    return tuple(float(da + i * dh) for i in range(count))


def parse_variants(raw, P, data, model, default_seed: str) -> Variants:
    """The ``variants`` section; every problem goes to P."""
    if raw is None:
        return Variants(seed=default_seed)
    if not isinstance(raw, dict):
        P.add("variants", f"found {type(raw).__name__}; expected a mapping with parameters: and optionally seed:",
              data, "variants")
        return Variants(seed=default_seed)
    P.check_keys(raw, "variants", ("parameters", "seed"), required=("parameters",))
    seed = raw.get("seed", default_seed)
    if not isinstance(seed, (str, int)) or isinstance(seed, bool):
        P.add("variants.seed", f"found {seed!r}; expected a string", raw, "seed")
        seed = default_seed
    params = raw.get("parameters") or {}
    if not isinstance(params, dict):
        P.add("variants.parameters", f"found {type(params).__name__}; expected a mapping parameter: values",
              raw, "parameters")
        return Variants(seed=str(seed))
    known = [p.name for p in model.parameters] if model is not None else None
    choices = {}
    for name, spec in params.items():
        where = f"variants.parameters.{name}"
        if known is not None and name not in known:
            P.add(where, f"unknown parameter '{name}'{did_you_mean(str(name), known)}; the system declares "
                         f"{', '.join(known)}", params, name)
            continue
        if isinstance(spec, list):
            if not spec or len(spec) > MAX_VALUES or not all(_number(v) for v in spec):
                P.add(where, f"found {spec!r}; expected a list of 1 to {MAX_VALUES} numbers", params, name)
                continue
            values = tuple(float(v) for v in spec)
        elif isinstance(spec, dict):
            values = _grid(P, spec, where, params, name)
            if values is None:
                continue
        else:
            P.add(where, f"found {spec!r}; expected a list of values [1, 2, 3] or a grid "
                         f"{{from: 0.1, to: 0.5, step: 0.1}}", params, name)
            continue
        if len(set(values)) != len(values):
            P.add(where, f"values {list(values)} repeat; each value once", params, name)
            continue
        choices[str(name)] = values
    return Variants(seed=str(seed), choices=choices)
