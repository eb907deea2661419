"""Checks of a system file that need the whole of it: names nhstudy itself generates, the kinetic
energy's form and inertia, and the size of chains of eliminations. Each adds located problems to
the file's Problems collector (nhstudy.input.model._build calls them once the parts they read are valid).
"""
from __future__ import annotations

import sympy as sp

from .budget import MAX_SUBSTITUTED_NODES, reaches_itself, substituted_sizes
from .expr import is_velocity, sym, to_text, vel

__all__ = ["generated_name", "check_generated_names", "check_kinetic", "check_mass_rows", "check_eliminations",
           "check_saddle"]


def generated_name(name, coordinates, constraints, quantities=None) -> str | None:
    """What nhstudy itself calls ``name`` (a momentum p_<coordinate>, a multiplier
    lambda_<constraint>, time, pi or a named kinematic quantity of the body form), or None. A
    declared name equal to one of these would silently mean two things (a parameter p_x made the
    Hamiltonian 0), so it is refused."""
    if not isinstance(name, str):
        return None
    if name == "t":
        return "time"
    if name == "pi":
        return "the number pi"
    if name.startswith("p_") and name[2:] in coordinates:
        return f"the momentum conjugate to the coordinate {name[2:]}"
    if name.startswith("lambda_") and name[7:] in constraints:
        return f"the multiplier of the constraint {name[7:]}"
    if quantities is not None and quantities.is_name(name):
        return "a named kinematic quantity of the body form (w_F_i, e_F_i_G_j, r_P_i, v_P_i)"
    return None


def check_generated_names(P, data, coords, params, invariants, constraints, body_spec=None):
    """Coordinates, parameters and invariants may not have a name nhstudy gives to something else."""
    quantities = None
    if body_spec is not None:
        from .bodies.quantities import Quantities
        quantities = Quantities(body_spec, coords)
    for section, names in (("coordinates", coords), ("parameters", params), ("invariants", invariants)):
        container = data.get(section)
        for n in names:
            why = generated_name(n, coords, constraints, quantities)
            if why and n not in ("t", "pi"):            # those two are refused as reserved words already
                key = coords.index(n) if section == "coordinates" else n
                P.add(f"coordinates[{key}]" if section == "coordinates" else f"{section}.{n}",
                      f"'{n}' is the name nhstudy gives to {why}; a declared name may not be one of them (it "
                      f"would mean two things): rename it", container, key)


def check_eliminations(P, cons, holo):
    """Eliminated coordinates are substituted into each other's solutions: refuse a circle of them,
    and a chain whose written-out solution would be too large (each one using the last twice
    doubles it)."""
    solutions = {h.eliminate: h.solution for h in holo if h.eliminate}
    sizes = substituted_sizes(solutions)
    items = cons.get("holonomic") if isinstance(cons, dict) else None
    big = {c for c, n in sizes.items() if n > MAX_SUBSTITUTED_NODES}
    for h in holo:
        if not h.eliminate or h.eliminate not in big:
            continue
        if any(s.name in big for s in h.solution.free_symbols) and not reaches_itself(h.eliminate, solutions):
            continue                  # reported where the chain grows past the limit
        idx = next((k for k, x in enumerate(items or []) if isinstance(x, dict) and x.get("name") == h.name), None)
        item = items[idx] if idx is not None else None
        P.add(f"constraints.holonomic[{idx}].eliminate" if idx is not None else f"contacts ({h.name})",
              f"'{h.eliminate}' solved from this constraint and written out in the remaining coordinates "
              f"would have more than {MAX_SUBSTITUTED_NODES} nodes, or the eliminated coordinates depend on each "
              f"other in a circle; keep some of these constraints (drop eliminate) so multipliers enforce them",
              item, "eliminate")


def check_kinetic(P, data, T, coords):
    """T is a quadratic form in the velocities plus terms linear in them and terms without them,
    with a quadratic part that is not zero (a kinetic energy linear in the velocities has a zero mass
    matrix; one of higher degree has no mass matrix at all)."""
    vels = [vel(c) for c in coords]
    used = [v for v in vels if T.has(v)]
    if not used:
        P.add("kinetic", f"found {to_text(T)[:80]}, which does not depend on any velocity; expected a "
                         f"kinetic energy quadratic in {', '.join(v.name for v in vels) or 'the velocities'}",
              data, "kinetic")
        return
    quadratic = False
    for i, v in enumerate(used):
        dv = sp.diff(T, v)            # once per velocity (each diff walks all of T)
        for w in used[i:]:
            h = sp.diff(dv, w)
            left = sorted(s.name for s in h.free_symbols if is_velocity(s))
            if left:
                P.add("kinetic", f"must be quadratic in the velocities (a quadratic form plus terms linear in "
                                 f"them), but d2T/d{v.name}d{w.name} still contains {', '.join(left)}: a term of "
                                 f"higher degree, or a function of a velocity", data, "kinetic")
                return
            quadratic = quadratic or h != 0
    if not quadratic:
        P.add("kinetic", "is linear in the velocities, so the mass matrix d2T/du2 is zero; expected a kinetic "
                         "energy with a quadratic part such as m/2*dot(x)**2", data, "kinetic")


def check_mass_rows(P, data, T, coords, holo, nonholo, values):
    """A velocity that T does not involve (at the parameter values) and that no constraint ties to the
    others makes the mass matrix singular everywhere: refused here rather than when integrating."""
    subs = {sym(k): sp.Float(v) for k, v in values.items()}
    eliminated = {h.eliminate: h.solution for h in holo if h.eliminate}
    elim_vels = [vel(c) for c, sol in eliminated.items()]
    for c in coords:
        if c in eliminated:
            continue
        v = vel(c)
        dv = sp.diff(T, v)            # once per velocity, and the row only as far as its first nonzero
        if any(sp.diff(dv, vel(d)).xreplace(subs) != 0 for d in coords):
            continue
        if any(T.has(ev) and sol.has(sym(c)) for ev, sol in zip(elim_vels, eliminated.values())):
            continue
        tied = any(n.expr.has(v) for n in nonholo) or any(h.expr.has(sym(c)) for h in holo if not h.eliminate)
        if tied:
            continue
        at = " at the parameter values" if any(sp.diff(T, v, vel(d)) != 0 for d in coords) else ""
        P.add("kinetic", f"does not involve dot({c}){at}, and no constraint determines it: the mass matrix is "
                         f"singular (a zero mass or inertia?); expected every velocity in the kinetic energy",
              data, "kinetic")


def _constraint_place(data, name):
    """(YAML path, container, key) of the declared constraint ``name``, or None (a generated one)."""
    cons = data.get("constraints") if isinstance(data, dict) else None
    for kind in ("nonholonomic", "holonomic"):
        items = cons.get(kind) if isinstance(cons, dict) else None
        for i, item in enumerate(items if isinstance(items, list) else ()):
            if isinstance(item, dict) and item.get("name") == name:
                return f"constraints.{kind}[{i}]", item, "name"
    return None


def check_saddle(P, data, model):
    """The saddle-point matrix [[M, A^T], [A, 0]] must be regular somewhere (nhstudy.input.regularity):
    dependent or contradicting constraint rows, or a mass matrix singular on the motions the
    constraints allow, at every sampled state, are refused (located at the last row involved, or at
    the kinetic energy). Singular only at some states (a coordinate singularity) is accepted."""
    from .regularity import saddle_verdict
    v = saddle_verdict(model)
    if v is None:
        return
    if v.kind in ("dependent", "inconsistent"):
        rows = ", ".join(v.rows)
        if v.kind == "dependent":
            message = (f"the constraint rows are dependent {v.everywhere} (rank {v.rank} of {v.m}: {rows}): "
                       f"together they say no more than {v.rank} of them, so their multipliers are not "
                       f"determined; remove a redundant constraint")
        else:
            message = (f"the constraints {rows} contradict each other {v.everywhere}: their rows are dependent "
                       f"(rank {v.rank} of {v.m}) but their offsets are not, so no velocity satisfies them all; "
                       f"remove or correct one of them")
        place = next((p for p in map(lambda r: _constraint_place(data, r), reversed(v.rows)) if p), None)
        if place is None:
            P.add("contacts" if "contacts" in data else "constraints", message)
        else:
            P.add(place[0], message, place[1], place[2])
        return
    key = "kinetic" if "kinetic" in data else "bodies" if "bodies" in data else "particles"
    massless = _massless_parts(model, v.direction) if v.kind == "mass" else []
    if v.kind == "infinite":
        P.add(key if v.what == "the mass matrix" else "constraints",
              f"{v.what} is infinite {v.everywhere} at the parameter values (numbers beyond the floats, "
              f"about 1.8e308); expected parameters of a size the equations can be computed with",
              data, key if v.what == "the mass matrix" else "constraints")
        return
    from .regularity import MASS_RTOL
    on = " on the motions the constraints allow" if v.constrained else ""
    inertia = (f"no inertia along {v.direction}" if v.ratio == 0 else
               f"the inertia along {v.direction} is only {v.ratio:.2g} of its largest entry, below the "
               f"{MASS_RTOL:g} that a solve in double precision tells from zero")
    sizes = ", or masses and inertias of too different sizes" if v.ratio else ""
    if massless:
        section, name, what = massless[0]
        parts = "; ".join(f"the {KIND[s]} '{n}' has {w}" for s, n, w in massless)
        P.add(f"{section}.{name}.mass", f"the mass matrix is singular{on} {v.everywhere} ({inertia}): {parts}, and "
                                        f"nothing else gives that motion inertia; give the part a mass or inertia, "
                                        f"or a constraint that determines it", data[section][name], "mass")
        return
    P.add(key, f"the mass matrix is singular{on} {v.everywhere} ({inertia}): a zero mass or inertia, or a "
               f"velocity missing from the kinetic energy that no constraint determines{sizes}; expected a "
               f"kinetic energy positive on every motion the constraints allow", data, key)


KIND = {"bodies": "body", "particles": "particle"}


def _massless_parts(model, direction):
    """(section, name, 'mass 0' | 'inertia 0' | 'mass 0 and inertia 0') of the body-form parts without
    mass (or inertia) whose velocity (or angular velocity) moves along ``direction`` (a combination of
    velocities such as dot(theta)): the parts a singular mass matrix is missing."""
    from .expr import ExprError, is_velocity, parse
    if model.body_spec is None:
        return []
    try:
        moving = {s for s in parse(direction).free_symbols if is_velocity(s)}
    except ExprError:
        return []
    values = {sym(p.name): sp.Float(p.value) for p in model.parameters}
    elements = {e.name: e for e in model.elements}

    def zero(e):
        return sp.sympify(e).xreplace(values).is_zero is True

    def along(comps):
        return any(sp.sympify(c).has(*moving) for c in comps or ())
    out = []
    for section, parts in (("bodies", model.body_spec.bodies), ("particles", model.body_spec.particles)):
        for part in parts:
            el = elements.get(part.name)
            if el is None:
                continue
            no_mass = zero(part.mass) and along(el.velocity)
            no_inertia = el.inertia is not None and all(zero(x) for row in el.inertia for x in row) \
                and along(el.angular_velocity)
            if no_mass or no_inertia:
                what = " and ".join(w for w, f in (("mass 0", zero(part.mass)), ("inertia 0", no_inertia)) if f)
                out.append((section, part.name, what))
    return out
