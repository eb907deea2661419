"""``matrix``: a named piece of the tool's own derivation equals the claimed expression(s).

Targets (coordinates are those left after holonomic elimination, in file order, unless
``keep_holonomic: true`` keeps every holonomic constraint with a multiplier, as papers that write
all coordinates do):

    mass_matrix, coriolis, constraint_matrix,      matrices (lists of rows); mdot_minus_2c is
    mdot_minus_2c                                  dM/dt - 2C of the manipulator form (skew-symmetric)
    gravity, inputs, forcing, forces, momenta,     vectors (a list in coordinate order, or a mapping
    accelerations, equations_of_motion             coordinate: expression, which may be partial)
    multipliers                                    vector by constraint name
    hamilton_equations                             mapping "dot(q)" / "dot(p_q)": right-hand side
    energy, lagrangian, hamiltonian                scalars

Momenta are named ``p_<coordinate>`` (nhstudy.derive.hamiltonian.momentum_symbols); multipliers
``lambda_<constraint>``. ``equations_of_motion`` is the right side f + A^T lambda of
M u' = f + A^T lambda; ``hamilton_equations`` are q' = dH/dp and p' = -dH/dq + Q + A^T lambda.
With ``hamiltonian: H(q, p)`` (a paper's H) they are the tool's differentiation of that H instead
(Q at q' = dH/dp), and the detail says whether the claim also holds with the system's own H: an
equation can be true of the system and still not follow from the paper's H.
The comparison is an identity (over all states and parameter values), not only on the distribution.
"""
from __future__ import annotations

import sympy as sp

from ..derive.hamiltonian import momentum_symbols
from ..input.expr import sym
from .compare import compare
from .spec import momentum_name, multiplier_name

__all__ = ["KEY", "FIELDS", "TARGETS", "parse", "check"]

KEY = "matrix"
FIELDS = ("equals", "tol", "keep_holonomic", "hamiltonian")

MATRICES = ("mass_matrix", "coriolis", "constraint_matrix", "mdot_minus_2c")
VECTORS = ("gravity", "inputs", "forcing", "forces", "momenta", "accelerations", "equations_of_motion")
BY_CONSTRAINT = ("multipliers",)
SCALARS = ("energy", "lagrangian", "hamiltonian")
TARGETS = MATRICES + VECTORS + BY_CONSTRAINT + ("hamilton_equations",) + SCALARS


def _extra_names(names):
    coords = names.coordinates if names is not None else ()
    cons = names.constraints if names is not None else ()
    return {momentum_name(c) for c in coords} | {multiplier_name(c) for c in cons}


def parse(ck):
    target = ck.choice(KEY, TARGETS)
    tol = ck.number("tol", positive=True)
    keep = ck.flag("keep_holonomic")
    H = None
    if "hamiltonian" in ck.item:
        if target != "hamilton_equations":
            ck.add("hamiltonian", f"a hamiltonian of the claim's own is used by hamilton_equations only; found it "
                                  f"with {target!r}")
            return None
        H = ck.expr("hamiltonian", extra={momentum_name(c) for c in (ck.names.coordinates if ck.names else ())})
        if H is None:
            return None
    if target is None:
        return None
    if "equals" not in ck.item:
        ck.P.add(ck.where, "required key 'equals' is missing", ck.item)
        return None
    raw = ck.item["equals"]
    extra = _extra_names(ck.names)
    names = ck.names
    where = f"{ck.where}.equals"
    coords = () if names is None else (names.coordinates if keep else names.free)

    def one(text, path, container, key):
        return ck.expr("equals", extra=extra, text=text, path=path, container=container, ckey=key)

    if target in SCALARS:
        if isinstance(raw, (list, dict)):
            ck.add("equals", f"{target} is a scalar; found a {type(raw).__name__}, expected one expression")
            return None
        e = one(raw, where, ck.item, "equals")
        return None if e is None else {"target": target, "keep": keep, "tol": tol, "shape": "scalar", "value": e}
    if target in MATRICES:
        if not isinstance(raw, list) or not all(isinstance(r, list) for r in raw):
            ck.add("equals", f"{target} is a matrix; expected a list of rows such as [[m1 + m2, 0], [0, I2]]")
            return None
        want_rows = len(coords) if target != "constraint_matrix" else None
        if names is not None and want_rows is not None and (len(raw) != want_rows or any(len(r) != want_rows for r in raw)):
            ck.add("equals", f"{target} is {want_rows} x {want_rows} (coordinates {', '.join(coords)}); found "
                             f"{len(raw)} row(s) of length(s) {', '.join(str(len(r)) for r in raw)}")
            return None
        rows = []
        for i, r in enumerate(raw):
            row = [one(v, f"{where}[{i}][{j}]", r, j) for j, v in enumerate(r)]
            if any(v is None for v in row):
                return None
            rows.append(row)
        return {"target": target, "keep": keep, "tol": tol, "shape": "matrix", "value": sp.Matrix(rows)}
    # vectors: a list in order, or a mapping by key
    if target == "hamilton_equations":
        keys = [f"dot({c})" for c in coords] + [f"dot({momentum_name(c)})" for c in coords]
    elif target in BY_CONSTRAINT:
        keys = list(names.constraints) if names is not None else None
    else:
        keys = list(coords) if names is not None else None
    if isinstance(raw, dict):
        out = {}
        for k, v in raw.items():
            if keys is not None and k not in keys:
                from ..core.errors import did_you_mean
                ck.P.add(f"{where}.{k}", f"'{k}' is not an entry of {target}" + did_you_mean(str(k), keys)
                         + f"; the entries are {', '.join(keys)}", raw, k)
                continue
            e = one(v, f"{where}.{k}", raw, k)
            if e is not None:
                out[k] = e
        return {"target": target, "keep": keep, "tol": tol, "shape": "mapping", "value": out, "H": H} if out else None
    if isinstance(raw, list) and target != "hamilton_equations":
        if keys is not None and len(raw) != len(keys):
            ck.add("equals", f"{target} has {len(keys)} entries ({', '.join(keys)}); found {len(raw)}")
            return None
        vals = [one(v, f"{where}[{i}]", raw, i) for i, v in enumerate(raw)]
        if any(v is None for v in vals):
            return None
        return {"target": target, "keep": keep, "tol": tol, "shape": "list", "value": vals}
    ck.add("equals", f"{target} is a vector; expected a list or a mapping entry: expression")
    return None


def hamilton_equations_of(H, env, keep):
    """{"dot(q)": dH/dp, "dot(p_q)": -dH/dq + Q + A^T lambda} of a given H(q, p) (a paper's), with
    the system's forces Q taken at the velocities q' = dH/dp."""
    eq = env.equations("hamiltonian", keep)
    ps = momentum_symbols(eq.q)
    qdot = [sp.diff(H, p) for p in ps]
    to_flow = dict(zip(eq.u, qdot))
    forces = [sp.sympify(f).xreplace(to_flow) for f in eq.forces]
    lam = sp.Matrix([sym(multiplier_name(c)) for c in eq.constraint_names]) if eq.m else None
    cforce = list(eq.constraint_matrix.T * lam) if eq.m else [0] * eq.n
    out = {f"dot({qi.name})": v for qi, v in zip(eq.q, qdot)}
    for i, (qi, p) in enumerate(zip(eq.q, ps)):
        out[f"dot({p.name})"] = -sp.diff(H, qi) + forces[i] + cforce[i]
    return out


def actual(target, env, keep, H=None):
    """{entry key: expression} (vectors), a Matrix, or a scalar: the tool's own value (with ``H``,
    hamilton_equations of that H)."""
    if H is not None and target == "hamilton_equations":
        return hamilton_equations_of(H, env, keep)
    from ..derive import calculate_accelerations, calculate_multipliers
    if target in ("coriolis", "gravity", "inputs", "mdot_minus_2c"):
        eq = env.equations("manipulator", keep)
        x = eq.extra
        if target == "mdot_minus_2c":
            M = x["mass_matrix"]
            Mdot = sum((sp.diff(M, qi) * ui for qi, ui in zip(eq.q, eq.u)), sp.zeros(*M.shape))
            return (Mdot - 2 * x["coriolis"]).applyfunc(sp.expand)
        return x[target] if target == "coriolis" else dict(zip([q.name for q in eq.q], list(x[target])))
    if target in ("hamiltonian", "momenta", "hamilton_equations"):
        eq = env.equations("hamiltonian", keep)
    else:
        eq = env.equations("lagrange_dalembert", keep)
    qn = [q.name for q in eq.q]
    lam = sp.Matrix([sym(multiplier_name(c)) for c in eq.constraint_names]) if eq.m else sp.zeros(0, 1)
    if target == "mass_matrix":
        return eq.mass_matrix
    if target == "constraint_matrix":
        return eq.constraint_matrix
    if target == "energy":
        return eq.energy
    if target == "lagrangian":
        return eq.energy - 2 * _potential(env, keep)
    if target == "hamiltonian":
        return eq.extra["H"]
    if target == "momenta":
        return dict(eq.extra["momenta"])
    if target == "forcing":
        return dict(zip(qn, list(eq.forcing)))
    if target == "forces":
        return dict(zip(qn, list(eq.forces)))
    if target in ("accelerations", "multipliers"):
        from ..derive.closed_form import closed_form_gate
        why = closed_form_gate(eq)
        if why is not None:
            raise ValueError(f"the symbolic {target} are too large to form: {why}")
        if target == "accelerations":
            return dict(zip(qn, list(calculate_accelerations(eq))))
        return dict(zip(eq.constraint_names, list(calculate_multipliers(eq))))
    if target == "equations_of_motion":
        total = eq.forcing + (eq.constraint_matrix.T * lam if eq.m else sp.zeros(eq.n, 1))
        return dict(zip(qn, list(total)))
    if target == "hamilton_equations":
        out = dict(eq.extra["equations"])
        if eq.m:
            ps = momentum_symbols(eq.q)
            # A(q) in the momenta is A(q) itself; the constraint force A^T lambda acts on each dot(p)
            force = eq.constraint_matrix.T * lam
            for i, p in enumerate(ps):
                out[f"dot({p.name})"] = out[f"dot({p.name})"] + force[i]
        return out
    raise KeyError(target)  # pragma: no cover - parse() admits TARGETS only


def _potential(env, keep):
    from ..derive.common import reduce_model
    from .env import unreduced
    return reduce_model(unreduced(env.model) if keep else env.model).V


def check(spec, env, assume):
    target, keep = spec["target"], spec["keep"]
    H = spec.get("H")
    if H is not None:
        H = env.expand(H, assume, eliminate=not keep)
        own = check({**spec, "H": None}, env, assume)
    act = actual(target, env, keep, H)
    sub = (lambda e: env.expand(e, assume, eliminate=not keep))
    asub = (lambda e: sp.sympify(e).xreplace(assume) if assume else sp.sympify(e))
    shape, val = spec["shape"], spec["value"]
    if shape == "scalar":
        keys, cl, ac = [target], [sub(val)], [asub(act)]
    elif shape == "matrix":
        if act.shape != val.shape:
            return {"verdict": "refuted", "measured": None, "difference": None,
                    "detail": f"the tool's {target} is {act.shape[0]} x {act.shape[1]}; the claim is "
                              f"{val.shape[0]} x {val.shape[1]}"}
        keys = [f"[{i}][{j}]" for i in range(val.rows) for j in range(val.cols)]
        cl = [sub(val[i, j]) for i in range(val.rows) for j in range(val.cols)]
        ac = [asub(act[i, j]) for i in range(val.rows) for j in range(val.cols)]
    else:
        items = list(act.items())
        if shape == "list":
            keys = [k for k, _ in items]
            cl = [sub(v) for v in val]
        else:
            keys = list(val)
            cl = [sub(val[k]) for k in keys]
        ac = [asub(act[k]) for k in keys]
    rec = compare(cl, ac, env, rtol=spec["tol"])
    rec["entries"] = keys
    if rec["verdict"] == "refuted" and len(keys) > 1:
        wrong = [keys[i] for i in rec.pop("wrong_entries", [])]
        rec["detail"] += f"; wrong entries: {', '.join(wrong)}"
        rec["difference"] = {k: d for k, d in zip(keys, rec["difference"]) if d != "0"}
        rec["wrong_entries"] = wrong     # entry keys; check_claims leaves them out of the record
    else:
        rec.pop("wrong_entries", None)
    if H is not None:
        rec["detail"] = (f"{target} of the claim's hamiltonian, differentiated by the tool: " + rec["detail"]
                         + f"; with the system's own H{' (unreduced)' if keep else ''} the claim is "
                           f"{own['verdict']}")
        rec["with_system_hamiltonian"] = own["verdict"]
        return rec
    rec["detail"] = f"{target} of the tool's {'unreduced ' if keep else ''}derivation: " + rec["detail"]
    return rec
