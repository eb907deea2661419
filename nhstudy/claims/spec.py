"""Validation helpers shared by every claim kind, and the names a claim may use.

A claim expression may use: the system's coordinates (eliminated ones too) and their velocities
``dot(q)``, its parameters, ``t``, its named invariants (``sigma1`` ...), the study's
``definitions`` (``rho8: sqrt(g**2 + h**2)``) and the names a kind adds (momenta ``p_x``,
multipliers ``lambda_<constraint>``, constants of a closed form). Invariants and definitions are
replaced by their own expressions before anything is compared, so a claim means exactly what it
would mean written out in coordinates.
"""
from __future__ import annotations

import re

import sympy as sp

from ..input.budget import MAX_SUBSTITUTED_NODES, reaches_itself, substituted_sizes
from ..core.errors import did_you_mean
from ..input.expr import ExprError, is_velocity, parse, sym, velocity_of

__all__ = ["Names", "Checker", "COMMON_KEYS", "IDENT_RE", "definitions_of", "parse_definitions",
           "momentum_name", "multiplier_name"]

IDENT_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
COMMON_KEYS = ("name", "source", "note", "must_hold", "assume", "trace", "reading", "unreadable")


def momentum_name(coordinate: str) -> str:
    """The momentum conjugate to a coordinate, as nhstudy.derive.hamiltonian.momentum_symbols names it."""
    return f"p_{coordinate}"


def multiplier_name(constraint: str) -> str:
    """The multiplier of a constraint in claims about equations with multipliers."""
    return f"lambda_{constraint}"


class Names:
    """What a claim may refer to, from the model and the study's definitions."""

    def __init__(self, model, definitions: dict, equilibria=(), sweeps=()):
        self.model = model
        self.sweeps = tuple(sweeps)       # equilibrium sweeps: value claims at their located changes
        self.coordinates = tuple(model.coordinates)
        self.free = tuple(model.free_coordinates)
        self.parameters = tuple(p.name for p in model.parameters)
        self.invariants = dict(model.invariants)
        self.definitions = dict(definitions)
        self.equilibria = tuple(equilibria)
        self.constraints = tuple([h.name for h in model.holonomic] + [c.name for c in model.nonholonomic])
        self.quantities = getattr(model, "quantities", None)     # body form: w_F_i, e_F_i_G_j, r_P_i, v_P_i

    def base(self) -> set:
        out = {*self.coordinates, *self.parameters, "t", *self.invariants, *self.definitions}
        return out | self.quantities.names() if self.quantities is not None else out

    def expand(self, expr):
        """Replace definitions and invariants (and a body-form system's named kinematic quantities)
        by their expressions (definitions may use all of them)."""
        subs = {sym(k): v for k, v in self.invariants.items()}
        subs.update({sym(k): v for k, v in self.definitions.items()})
        for _ in range(len(subs) + 2):
            new = expr.xreplace(subs)
            if new == expr:
                break
            expr = new
        return self.quantities.expand(expr) if self.quantities is not None else expr


def definitions_of(container) -> object:
    return container.get("definitions") if isinstance(container, dict) else None


def parse_definitions(raw, P, container, model) -> dict:
    """The study's ``definitions`` mapping name -> expression; problems are added to P."""
    if raw is None:
        return {}
    if not isinstance(raw, dict):
        P.add("definitions", f"found {type(raw).__name__}; expected a mapping name: expression such as "
                             f"{{rho8: sqrt(g**2 + h**2)}}", container, "definitions")
        return {}
    taken = {*model.coordinates, *(p.name for p in model.parameters), "t", "pi", "dot"}
    out, broken = {}, set()
    for name, text in raw.items():
        where = f"definitions.{name}"
        if not isinstance(name, str) or not IDENT_RE.match(name):
            P.add(where, f"found the name {name!r}; expected letters, digits and _", raw, name)
            continue
        if name in taken:
            P.add(where, f"'{name}' is already a coordinate or parameter of {model.name}; a definition needs a "
                         f"new name", raw, name)
            continue
        if model.generated_name(name) and name not in taken:
            P.add(where, f"'{name}' is the name nhstudy gives to {model.generated_name(name)}; a definition needs a "
                         f"new name", raw, name)
            continue
        if name in model.invariants:
            P.add(where, f"'{name}' is already an invariant of {model.name} "
                         f"({model.invariants[name]}); use it directly or choose a new name", raw, name)
            continue
        try:
            out[name] = parse(text)
        except ExprError as exc:
            P.add(where, f"{exc} (found {text!r})", raw, name)
            broken.add(name)
    allowed = {*taken, *broken, *model.invariants, *out} - {"pi", "dot"}
    if getattr(model, "quantities", None) is not None:
        allowed |= model.quantities.names()
    for name, e in list(out.items()):
        bad = _unknown(e, allowed, model.coordinates)
        if bad:
            P.add(f"definitions.{name}", f"undeclared name(s) {', '.join(bad)}; a definition may use coordinates, "
                                         f"their velocities, parameters, t, invariants and other definitions"
                  + did_you_mean(bad[0], sorted(allowed)), raw, name)
            out.pop(name)
            broken.add(name)
    # size: written out with every definition it uses substituted (a chain of squares doubles each step)
    sizes = substituted_sizes({**model.invariants, **out})
    big = {n for n in out if sizes.get(n, 0) > MAX_SUBSTITUTED_NODES and not reaches_itself(n, out)}
    for name in sorted(big, key=lambda n: sizes.get(n, 0)):
        if not any(s.name in big for s in out[name].free_symbols):     # where it grows past the limit
            P.add(f"definitions.{name}", f"written out with the definitions it uses, this expression would have more "
                                         f"than {MAX_SUBSTITUTED_NODES} nodes (each definition used several times "
                                         f"multiplies the size); define fewer levels or use them fewer times", raw, name)
    for name in big:
        out.pop(name)
        broken.add(name)
    # cycles: a definition that (through others) refers to itself
    for name in list(out):
        seen, stack = set(), [name]
        while stack:
            cur = stack.pop()
            for s in out.get(cur, sp.Integer(0)).free_symbols:
                if s.name == name:
                    P.add(f"definitions.{name}", f"'{name}' is defined in terms of itself (through "
                                                 f"{cur}); definitions may not be circular", raw, name)
                    stack = []
                    break
                if s.name in out and s.name not in seen:
                    seen.add(s.name)
                    stack.append(s.name)
    # a definition reported above is still a name (not reported again as undeclared where it is used)
    for name in broken:
        out.setdefault(name, sym(name))
    return out


def _unknown(e, allowed, coordinates):
    out = []
    for s in e.free_symbols:
        if is_velocity(s):
            if velocity_of(s) not in coordinates:
                out.append(s.name)
        elif s.name not in allowed:
            out.append(s.name)
    return sorted(out)


class Checker:
    """Validates one claim mapping; every problem goes to the shared Problems collector."""

    def __init__(self, P, item: dict, where: str, names: Names | None):
        self.P, self.item, self.where, self.names = P, item, where, names

    def add(self, key, message):
        path = f"{self.where}.{key}" if key else self.where
        self.P.add(path, message, self.item, key if key in self.item else None)

    def expr(self, key, *, extra=(), required=True, text=None, path=None, container=None, ckey=None,
             positions_only=False):
        """Parse ``item[key]`` (or the given text) and check its names; returns sympy or None."""
        container = self.item if container is None else container
        ckey = key if ckey is None else ckey
        where = path or f"{self.where}.{key}"
        if text is None:
            if ckey not in container:
                if required:
                    self.P.add(self.where, f"required key '{key}' is missing", self.item)
                return None
            text = container[ckey]
        try:
            e = parse(text, allow_dot=not positions_only)
        except ExprError as exc:
            shown = f" (found {text!r})" if isinstance(text, str) and len(text) < 120 else ""
            self.P.add(where, f"{exc}{shown}", container, ckey)
            return None
        if self.names is not None:
            allowed = self.names.base() | set(extra)
            bad = _unknown(e, allowed, self.names.coordinates)
            if bad:
                choices = sorted(allowed)
                self.P.add(where, f"undeclared name(s) {', '.join(bad)}; a claim may use the coordinates "
                                  f"{', '.join(self.names.coordinates)} and their velocities dot(q), the parameters "
                                  f"{', '.join(self.names.parameters) or '(none)'}, t, invariants, definitions"
                                  + (f" and {', '.join(sorted(extra))}" if extra else "")
                                  + did_you_mean(bad[0], choices), container, ckey)
                return None
        return e

    def number(self, key, *, positive=False, default=None):
        if key not in self.item:
            return default
        v = self.item[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or v != v or v in (float("inf"), float("-inf")) \
                or (positive and v <= 0):
            self.add(key, f"found {v!r}; expected {'a positive' if positive else 'a finite'} number")
            return default
        return float(v)

    def flag(self, key, default=False):
        """``item[key]`` as true or false (``default`` when absent or not a boolean)."""
        v = self.item.get(key, default)
        if not isinstance(v, bool):
            self.add(key, f"found {v!r}; expected true or false")
            return default
        return v

    def choice(self, key, choices, default=None):
        if key not in self.item:
            return default
        v = self.item[key]
        if v not in choices:
            self.add(key, f"found {v!r}; expected one of {', '.join(map(str, choices))}"
                     + did_you_mean(str(v), [str(c) for c in choices]))
            return default
        return v

    def name_list(self, key, *, required=False):
        """A list of new identifiers (constants of a closed form, ...)."""
        if key not in self.item:
            if required:
                self.P.add(self.where, f"required key '{key}' is missing", self.item)
            return []
        v = self.item[key]
        if isinstance(v, dict):
            v = list(v)
        if not isinstance(v, list) or not all(isinstance(x, str) and IDENT_RE.match(x) for x in v):
            self.add(key, f"found {v!r}; expected a list of names such as [alpha1, beta1]")
            return []
        if self.names is not None:
            clash = [x for x in v if x in self.names.base()]
            if clash:
                self.add(key, f"{', '.join(clash)} already name(s) a coordinate, parameter, invariant or definition; "
                              f"constants need new names")
            made = [x for x in v if x not in clash and self.names.model.generated_name(x)]
            if made:
                self.add(key, f"{made[0]} is the name nhstudy gives to {self.names.model.generated_name(made[0])}; "
                              f"constants need new names")
        return list(v)
