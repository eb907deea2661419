"""A Derivation as cache data, and back, checked against the model it is for.

What is stored: every formulation's Equations (all fields, expressions through the codec), the
status of each formulation and the constraint classification. What is not: the model (the
caller's is attached) and the bracket formulation's ``BracketStructure`` object, which is rebuilt
on first use (``Equations.extra["bracket"]``, from ``nhstudy.derive.bracket_structure``).

A decoded derivation is accepted only if it fits the model: the same system name, coordinates,
velocities, parameters (and values), eliminated coordinates and constraint names; matrices of the
right shapes; and no symbol outside the state, time, the parameters and the momenta. Anything else
is :class:`~nhstudy.cache.codec.CodecError` (the entry is ignored and rewritten).
"""
from __future__ import annotations

import dataclasses

import sympy as sp

from ..derive.equations import Equations
from ..input.expr import TIME, sym, vel
from .codec import CodecError, decode, encode

__all__ = ["derivation_payload", "derivation_from_payload"]

_FIELDS = [f.name for f in dataclasses.fields(Equations)]
_NOT_STORED = {"bracket"}          # Equations.extra entries that are objects: rebuilt on demand


class _Extra(dict):
    """``Equations.extra`` of a cached bracket formulation: the BracketStructure is rebuilt on first use."""

    def __init__(self, items, model):
        super().__init__(items)
        self._model = model

    def __missing__(self, key):
        if key != "bracket":
            raise KeyError(key)
        from ..derive import bracket_structure
        value = self["bracket"] = bracket_structure(self._model)
        return value

    def __contains__(self, key):         # there, as it was in the derivation (built when read)
        return key == "bracket" or super().__contains__(key)

    def get(self, key, default=None):
        return self[key] if key in self else default


def derivation_payload(der) -> dict:
    """The derivation as JSON-able data (Unstorable if some part of it is not data)."""
    eqs = {}
    for name, eq in der.equations.items():
        fields = {f: getattr(eq, f) for f in _FIELDS}
        fields["extra"] = {k: v for k, v in eq.extra.items() if k not in _NOT_STORED}
        eqs[name] = fields
    doc, table = encode({"equations": eqs, "status": dict(der.status), "constraints": dict(der.constraints)})
    return {"derivation": doc, "expressions": table}


def derivation_from_payload(payload, model):
    """The Derivation in ``payload`` with ``model`` attached; CodecError if it does not fit the model."""
    from ..derive import Derivation
    if not isinstance(payload, dict) or set(payload) != {"derivation", "expressions"}:
        raise CodecError("not a derivation entry")
    data = decode(payload["derivation"], payload["expressions"])
    if not isinstance(data, dict) or set(data) != {"equations", "status", "constraints"}:
        raise CodecError("not a derivation entry")
    status, constraints, raw = data["status"], data["constraints"], data["equations"]
    if not (isinstance(status, dict) and isinstance(constraints, dict) and isinstance(raw, dict)) \
            or "lagrange_dalembert" not in raw or not set(raw) <= set(status) \
            or any(status[k] != "ok" for k in raw) or not all(isinstance(v, str) for v in status.values()):
        raise CodecError("the formulations and their status do not agree")
    equations = {}
    for name, fields in raw.items():
        if not isinstance(fields, dict) or set(fields) != set(_FIELDS):
            raise CodecError(f"the {name} equations do not have the fields of Equations")
        _check(name, fields, model)
        extra = fields["extra"]
        if name == "bracket":
            extra = _Extra(extra, model)
        equations[name] = Equations(**{**fields, "extra": extra})
    return Derivation(model=model, equations=equations, status=status, constraints=constraints)


def _expected(model):
    free = model.free_coordinates
    q = tuple(sym(c) for c in free)
    u = tuple(vel(c) for c in free)
    names = [c.name for c in model.nonholonomic] + [h.name for h in model.holonomic if not h.eliminate]
    return q, u, names


def _check(name, f, model):
    q, u, names = _expected(model)
    n, m = len(q), len(names)
    params = tuple(p.symbol for p in model.parameters)
    same = (f["formulation"] == name and f["system"] == model.name and tuple(f["q"]) == q and tuple(f["u"]) == u
            and f["t"] == TIME and tuple(f["parameters"]) == params
            and f["parameter_values"] == model.parameter_values
            and isinstance(f["eliminated"], dict) and set(f["eliminated"]) == set(model.eliminated)
            and list(f["constraint_names"]) == names and len(f["constraint_kinds"]) == m
            and isinstance(f["holonomic"], dict) and isinstance(f["extra"], dict))
    if not same:
        raise CodecError(f"the {name} equations are not those of {model.name} as it is now")
    shapes = {"qdot": (n, 1), "mass_matrix": (n, n), "forcing": (n, 1), "constraint_matrix": (m, n),
              "constraint_affine": (m, 1), "constraint_bias": (m, 1), "forces": (n, 1)}
    for key, shape in shapes.items():
        if not isinstance(f[key], sp.MatrixBase) or f[key].shape != shape:
            raise CodecError(f"{name}.{key} is not a {shape[0]} x {shape[1]} matrix")
    allowed = set(q) | set(u) | {TIME} | set(params) | {sym(f"p_{s.name}") for s in q}
    exprs = [f["energy"], *f["eliminated"].values(), *f["holonomic"].values()]
    exprs += [e for key in shapes for e in f[key]]
    for e in exprs:
        if not isinstance(e, sp.Basic) or not e.free_symbols <= allowed:
            raise CodecError(f"{name} has an expression that is not one of {model.name}'s state and parameters")
