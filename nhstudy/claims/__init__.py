"""The claims engine: statements from a paper, a textbook or a student, checked against nhstudy's
own derivation and results (DESIGN.md, study section ``claims``).

Each kind lives in one small module registered by the key that names it in a claim:

    rate             d/dt of a function along motions equals an expression
    integral         a function is conserved along motions
    matrix           mass_matrix, coriolis, gravity, energy, hamiltonian, ... equals the tool's own
    bracket          a (non-holonomic or Poisson) bracket of two functions
    value            an expression at a named equilibrium (every point of a family), with ``tol``
    stability        stable / unstable over a family, a ``range`` of it, or at one equilibrium
    solution         a closed form satisfies the equations of motion
    hamilton_jacobi  a function S(q, constants, t) solves the Hamilton-Jacobi equation of H
    identity         two expressions are equal everywhere or on the constraint distribution
    trajectory       a simulated motion reverses an expression, its first zero, its final value
    eigenvalues      the reduced eigenvalues of an equilibrium at a family value
    flow             the velocities q' = dH/dp of a Hamiltonian at the momenta p = dS/dq of an S

Pipeline interface:
    ``validate(raw, problems, container, key, model=None)`` adds every problem of the section to
    ``problems`` (the study's collector); ``run(ctx) -> list[dict]`` returns the results.json
    ``claims`` list. Each record has ``name, kind, verdict (confirmed | refuted | undetermined),
    measured, detail, source, difference, must_hold, typo`` and ``failed`` (and ``reading``,
    ``readings``, ``unreadable``, ``verdict_text``, ``branches`` where they apply; ``method``: how it was
decided, "symbolic" or "numeric: 24 states × 8 parameter sets, max relative residual 3e-15";
``limit_reached: true`` where --time-limit stopped the check, which is then undetermined and not
cached: a cap, never a verdict). **The run fails
    (exit 1) iff ``claims_failed(records)``**, i.e. some record has ``failed: true`` = a ``must_hold`` claim that
    is not confirmed (refuted, or undetermined: what must hold has to be shown to hold). A refuted
    claim without ``must_hold`` is a finding, not a failure.

Study-level ``definitions`` (a mapping name -> expression, e.g. ``rho8: sqrt(g**2 + h**2)``) and
the system's ``invariants`` may be used in any claim expression; both are substituted by their
expressions before comparing.

Every claim may carry ``reading:`` (candidate repairs of what the paper printed) and
``unreadable:`` (the printed form is garbled text, not the paper's): nhstudy.claims.reading. A
claim about a family may name its ``branch:``: nhstudy.claims.branches; its record then has a
verdict per branch.
"""
from __future__ import annotations

import json
import time
from pathlib import Path


from ..input.budget import StageTimeout, stage_seconds, time_limit
from ..core.errors import Document, InputError, Problems, brief, did_you_mean
from ..core.keys import Keys, ListOf, OneOf
from ..input.expr import ExprError, parse, sym
from . import (bracket, branches, flow, hamilton_jacobi, identity, integral, matrix, parity, rate, reading,
               solution, spectrum, stability, trajectory, value)
from .env import Env
from .spec import COMMON_KEYS, Checker, Names, parse_definitions

__all__ = ["KINDS", "register_kind", "claim_keys", "claims_keys", "validate", "run", "claims_failed", "parse_claims", "check_claims",
           "check_model", "ParsedClaim"]

KINDS = {m.KEY: m for m in (rate, integral, matrix, bracket, value, stability, solution, hamilton_jacobi,
                             identity, trajectory, spectrum, flow)}


class ParsedClaim(tuple):
    """A validated claim: unpacks as (item, kind module, spec, assume); ``readings`` and
    ``unreadable`` (nhstudy.claims.reading) are attributes."""

    def __new__(cls, item, kind, spec, assume, readings=(), unreadable=None):
        self = super().__new__(cls, (item, kind, spec, assume))
        self.readings, self.unreadable = tuple(readings), unreadable
        return self


def register_kind(module):
    """Add a claim kind: a module with KEY, FIELDS, parse(checker) -> spec, check(spec, env) -> dict."""
    KINDS[module.KEY] = module


def claim_keys(kind) -> Keys:
    """The keys of a claim of ``kind`` (a module of KINDS), declared once: the check in ``validate`` and
    ``nhstudy schema study`` read it (a kind module may give the shape of its values as ``INNER``)."""
    return Keys((*COMMON_KEYS, kind.KEY, *kind.FIELDS), required=("name", kind.KEY),
                inner={"trace": ListOf(None), "reading": ListOf(reading.repair_keys(kind)), **getattr(kind, "INNER", {})})


def claims_keys() -> ListOf:
    """A ``claims:`` list: each claim of one of the kinds registered now."""
    return ListOf(OneOf(tuple(claim_keys(k) for k in KINDS.values())))


def claims_failed(records) -> bool:
    """True when a claim marked ``must_hold: true`` was refuted: the run must then fail."""
    return any(r.get("failed") for r in records or ())


def _load_model(container, P):
    ref = container.get("system") if isinstance(container, dict) else None
    if not isinstance(ref, str):
        return None
    try:
        from ..input.model import load_system, resolve_system
        path = resolve_system(ref, relative_to=Path(P.doc.path).parent)
        model = load_system(path)
        params = container.get("parameters")
        if isinstance(params, dict):
            try:
                model = model.with_parameters(params)
            except InputError:
                pass
        return model
    except InputError:
        return None   # the study's own validation reports a bad system reference


def _sweep_names(container):
    raw = container.get("sweeps") if isinstance(container, dict) else None
    if not isinstance(raw, list):
        return ()
    return tuple(e["name"] for e in raw if isinstance(e, dict) and isinstance(e.get("name"), str)
                 and "equilibrium" in e)


def _equilibrium_names(container):
    raw = container.get("equilibria") if isinstance(container, dict) else None
    if not isinstance(raw, list):
        return ()
    return tuple(e["name"] for e in raw if isinstance(e, dict) and isinstance(e.get("name"), str))


def parse_claims(raw, P, container, key, model=None, definitions=None):
    """Validated claims: a list of (item, kind module, spec); every problem is added to P."""
    if model is None:
        model = _load_model(container, P)
    if definitions is None:
        definitions = parse_definitions(container.get("definitions") if isinstance(container, dict) else None,
                                        P, container, model) if model is not None else {}
    names = Names(model, definitions, _equilibrium_names(container), _sweep_names(container)) \
        if model is not None else None
    out = []
    if raw is None:
        return out
    if not isinstance(raw, list):
        P.add(key, f"found {type(raw).__name__}; expected a list of claims, each a mapping with a name and one of "
                   f"{', '.join(KINDS)}", container, key)
        return out
    seen = set()
    for i, item in enumerate(raw):
        where = f"{key}[{i}]"
        if not isinstance(item, dict):
            P.add(where, f"found {item!r}; expected a mapping with a name and one of {', '.join(KINDS)}", raw, i)
            continue
        ck = Checker(P, item, where, names)
        name = item.get("name")
        if name is None:
            P.add(where, "required key 'name' is missing", raw, i)
        elif not isinstance(name, str) or not name.strip():
            ck.add("name", f"found {name!r}; expected a non-empty string")
        elif name in seen:
            ck.add("name", f"claim name {name!r} is used twice; names must be unique")
        if isinstance(name, str):
            seen.add(name)
        kinds = [k for k in KINDS if k in item]
        if len(kinds) != 1:
            unknown = [str(k) for k in item if k not in COMMON_KEYS and k not in KINDS
                       and not any(k in m.FIELDS for m in KINDS.values())]
            hint = f" (found the key '{unknown[0]}'{did_you_mean(unknown[0], KINDS)})" if unknown else ""
            P.add(where, (f"found no claim kind{hint}" if not kinds else f"found several kinds {', '.join(kinds)}")
                  + f"; a claim has exactly one of {', '.join(KINDS)}", raw, i)
            continue
        kind = KINDS[kinds[0]]
        P.check_keys(item, where, claim_keys(kind).allowed)
        ck.flag("must_hold")
        for k in ("source", "note"):
            if k in item and not isinstance(item[k], str):
                ck.add(k, f"found {item[k]!r}; expected a string")
        if "trace" in item and (not isinstance(item["trace"], list)
                                or not all(isinstance(x, str) for x in item["trace"])):
            ck.add("trace", f"found {item['trace']!r}; expected a list of names of other claims of this study")
        assume = _assume(ck, names)
        spec = kind.parse(ck)
        if spec is not None:
            readings, unreadable = reading.parse_readings(ck, kind, spec)
            out.append(ParsedClaim(item, kind, spec, assume, readings, unreadable))
    names_seen = {it.get("name") for it in raw if isinstance(it, dict) and isinstance(it.get("name"), str)}
    for i, item in enumerate(raw):
        if isinstance(item, dict) and isinstance(item.get("trace"), list):
            for t in item["trace"]:
                if isinstance(t, str) and t not in names_seen:
                    P.add(f"{key}[{i}].trace", f"'{t}' is not the name of a claim of this study"
                          + did_you_mean(t, [n for n in names_seen if isinstance(n, str)]), item, "trace")
                elif t == item.get("name"):
                    P.add(f"{key}[{i}].trace", "a claim cannot trace itself", item, "trace")
    return out


def _assume(ck, names):
    raw = ck.item.get("assume")
    if raw is None:
        return {}
    if not isinstance(raw, dict):
        ck.add("assume", f"found {raw!r}; expected a mapping parameter: value, such as {{F_amp: 0}}")
        return {}
    out = {}
    params = names.parameters if names is not None else ()
    for p, v in raw.items():
        if names is not None and p not in params:
            ck.P.add(f"{ck.where}.assume.{p}", f"'{p}' is not a parameter of {names.model.name}"
                     + did_you_mean(str(p), params) + f"; assume sets parameters, one of {', '.join(params)}", raw, p)
            continue
        try:
            e = parse(v, allow_dot=False)
        except ExprError as exc:
            ck.P.add(f"{ck.where}.assume.{p}", f"{exc}; expected a number or an expression of parameters", raw, p)
            continue
        bad = sorted(s.name for s in e.free_symbols if s.name not in params)
        if bad:
            ck.P.add(f"{ck.where}.assume.{p}", f"may use parameters only; found {', '.join(bad)}", raw, p)
            continue
        out[sym(str(p))] = e
    return out


def validate(raw, problems, container, key="claims", model=None):
    """Check the study's ``claims`` list (and its ``definitions``); problems go to ``problems``."""
    parse_claims(raw, problems, container, key, model=model)


def _check(kind, spec, env, assume) -> dict:
    try:
        return kind.check(spec, env, assume)
    except Exception as exc:   # a claim that cannot be checked is undetermined, never a crash
        return {"verdict": "undetermined", "measured": None,
                "detail": f"the check could not be completed: {type(exc).__name__}: {exc}"}


def _per_branch(kind, spec, env, assume, rec):
    """The claim on each branch of its family (nhstudy.claims.branches); ``rec`` is the claim's own
    record, which a named branch is decided by."""
    key = getattr(kind, "EQUILIBRIUM", None)
    if key is None or not isinstance(spec, dict) or "branch" not in spec:
        return rec
    named = spec.get("branch")
    parts = branches.parts(named, env.equilibria.get(spec.get(key)))
    if not parts:
        return rec
    out = []
    for b in parts:
        pts, _ = value.points_of(env, spec.get(key), None, b)
        if b is not named and not pts:
            continue                         # an empty rest of the family is no branch
        sub = rec if b is named else _check(kind, {**spec, "branch": b}, env, assume)
        out.append({"branch": b.label, "verdict": sub.get("verdict"), "measured": sub.get("measured"),
                    "samples": sub.get("samples"), "detail": sub.get("detail", "")})
    rec = dict(rec)
    rec["branches"] = out
    differ = len({b["verdict"] for b in out}) > 1
    if named is not None or differ:
        rec["detail"] = rec.get("detail", "") + "; per branch: " + "; ".join(
            f"{b['branch']}: {b['verdict']}" for b in out)
    return rec


def check_claims(parsed, env, log=lambda m: None, stage=None, on_record=None) -> list:
    """The records of the claims ``parsed`` in ``env``. ``stage(item, compute)`` -> (result, reused)
    may supply a claim's result from the stage cache (nhstudy.cache.stages); ``compute()`` returns
    {"record", "timed_out"}. ``on_record(record)`` is called with each record once it is made."""
    records = []
    for entry in parsed:
        def compute(entry=entry):
            return _check_one(entry, env)
        got, hit = stage(entry[0], compute) if stage is not None else (compute(), False)
        out = dict(got["record"])
        log(f"claim {out['name']}: {out.get('verdict_text') or out['verdict']}" + (" (reused)" if hit else ""))
        records.append(out)
        if on_record is not None:
            on_record(out)
    _traces(parsed, records)
    return records


def _check_one(entry, env) -> dict:
    item, kind, spec, assume = entry
    readings = getattr(entry, "readings", ())
    unreadable = getattr(entry, "unreadable", None)
    t0 = time.perf_counter()
    timed_out = False
    try:
        with time_limit(stage_seconds(), f"checking the claim {brief(item.get('name'))}", stage=True):
            if unreadable is not None:
                rec = {"verdict": "undetermined", "measured": None, "detail": ""}
                if kind is rate:
                    rec["printed_evidence"] = parity.rate_parity_evidence(spec, env, assume)
            else:
                rec = _per_branch(kind, spec, env, assume, _check(kind, spec, env, assume))
            if readings and (unreadable is not None or rec.get("verdict") != "confirmed"):
                results = [_per_branch(kind, r.spec, env, assume, _check(kind, r.spec, env, assume))
                           for r in readings]
                rec = reading.decide(rec, readings, results, unreadable)
    except StageTimeout as exc:
        timed_out = True
        # a safety cap, not a verdict: the record says the limit was reached (and is not stored)
        rec = {"verdict": "undetermined", "measured": None, "method": "none", "limit_reached": True,
               "detail": f"limit reached: {exc} (the time limit of one claim, --time-limit); not decided"}
    except Exception as exc:   # a claim that cannot be checked is undetermined, never a crash
        rec = {"verdict": "undetermined", "measured": None,
               "detail": f"the check could not be completed: {type(exc).__name__}: {exc}"}
    must = bool(item.get("must_hold", False))
    out = {"name": item["name"], "kind": kind.KEY, "verdict": rec.pop("verdict"),
           "measured": rec.pop("measured", None), "detail": rec.pop("detail", ""),
           "source": item.get("source", ""), "difference": rec.pop("difference", None),
           "must_hold": must}
    if item.get("note"):
        out["note"] = item["note"]
    if assume:
        out["assume"] = {k.name: str(v) for k, v in assume.items()}
    rec.pop("wrong_entries", None)
    out.update(rec)
    out.setdefault("typo", False)
    out.setdefault("method", "none")       # not decided by a check (unreadable as printed, no record)
    out["failed"] = bool(must) and out["verdict"] != "confirmed"
    out["seconds"] = round(time.perf_counter() - t0, 3)
    return {"record": out, "timed_out": timed_out}


def _step(name, r) -> str:
    if r.get("typo"):
        return f"{name}: refuted as printed, confirmed with the repair '{r['reading']['repair']}'"
    if r.get("unreadable"):
        return f"{name}: unreadable as printed, its reading {r.get('reading', {}).get('verdict', 'undetermined')}"
    d = r.get("difference")
    return f"{name}: {r['verdict']}" + (f" (difference {d})" if r["verdict"] == "refuted" and
                                         isinstance(d, str) and len(d) < 200 else "")


def _traces(parsed, records):
    """For a claim with ``trace: [other claims]`` (the results it is derived from, in order), say
    which of them the tool confirms and where the first refuted one is: the first appearance of
    the difference, as far as the tool can trace it. A step refuted as printed but confirmed with a
    repair (a typo), or unreadable as printed, counts by its reading."""
    by_name = {r["name"]: r for r in records}
    for (item, _, _, _), rec in zip(parsed, records):
        names = item.get("trace") or []
        if not names:
            continue
        parts, first = [], None
        for n in names:
            r = by_name.get(n)
            if r is None:
                continue
            parts.append(_step(n, r))
            if first is None and reading.effective_verdict(r) == "refuted":
                first = n
        rec["trace"] = [{"name": n, "verdict": by_name[n]["verdict"],
                         **({"typo": True} if by_name[n].get("typo") else {}),
                         **({"unreadable": True} if by_name[n].get("unreadable") else {})}
                        for n in names if n in by_name]
        rec["detail"] += "; traced through " + "; ".join(parts)
        if rec["verdict"] == "refuted":
            rec["detail"] += (f"; the first refuted step is {first}" if first else
                              "; every traced step is confirmed, so the difference first appears in this claim")


class _Quiet(Problems):
    def __init__(self, path):
        super().__init__(Document(Path(path), None, {}))


def run(ctx) -> list:
    """Check every claim of the study; the results.json ``claims`` list."""
    study = ctx.study
    raw = getattr(study, "claims", None)
    if not raw:
        return []
    container = dict(getattr(study, "raw", {}) or {})
    P = _Quiet(getattr(study, "path", "study"))
    parsed = parse_claims(raw, P, container, "claims", model=ctx.model)
    if P.items:
        raise InputError(P.items)
    defs = parse_definitions(container.get("definitions"), P, container, ctx.model)
    env = Env(ctx.model, ctx.derivation, Names(ctx.model, defs, _equilibrium_names(container), _sweep_names(container)),
              problem=ctx.problem, equilibria=ctx.equilibria, seed=ctx.seed, simulations=ctx.simulations)
    env.sweeps = getattr(ctx, "sweeps", {}) or {}
    hook = getattr(ctx, "on_record", None)
    return check_claims(parsed, env, getattr(ctx, "log", lambda m: None), _stage(ctx, container, parsed),
                        on_record=(lambda rec: hook("claims", rec)) if hook is not None else None)


def _stage(ctx, container, parsed=()):
    """``stage`` for check_claims from the run's stage cache: a claim's key is the claim itself and
    everything claims read (definitions, the names they may use, the formulations derived, the
    simulations' and equilibria entries' keys, the sweeps), so editing one claim re-checks it alone."""
    stages = getattr(ctx, "stages", None)
    if stages is None:
        return None
    from ..cache.stages import digest, files_read
    upstream = {"simulation": stages.keys_of("simulation"), "equilibria": stages.keys_of("equilibria")}
    # the other files a claim reads (a matches: system), by their content
    files = {id(entry[0]): files_read([entry[2], list(getattr(entry, "readings", ()) or ())]) for entry in parsed}
    context = digest({"definitions": container.get("definitions"), "equilibria": container.get("equilibria"),
                      "sweeps": container.get("sweeps"), "formulations": ctx.study.formulations,
                      "status": ctx.derivation.status, "seed": ctx.seed, "upstream": upstream})
    depends = [(k, n) for k, names in upstream.items() for n in names]
    # sweeps are not cached stages: their results are deterministic in their entries, except points
    # stopped by a time limit, which make the claims that may read them machine-dependent
    timed_out_sweep = "timeout" in json.dumps(getattr(ctx, "sweeps", None) or {}, default=str)

    def stage(item, compute):
        return stages.get("claim", str(item.get("name")), compute, claim=item, files=files.get(id(item)) or None,
                          context=context, depends=depends,
                          keep=lambda got: not got["timed_out"] and not timed_out_sweep)
    return stage


def check_model(model, claims, *, definitions=None, derivation=None, equilibria=None, seed=20261212,
                path="<claims>"):
    """Check a list of claim mappings against a model without a study file (library use, tests).

    ``definitions``: {name: expression text}; ``equilibria``: records in the results.json form.
    Raises InputError (every problem) when a claim is invalid."""
    from ..derive import derive
    container = {"claims": claims, "definitions": definitions,
                 "equilibria": [{"name": k} for k in (equilibria or {})]}
    P = _Quiet(path)
    defs = parse_definitions(definitions, P, container, model)
    parsed = parse_claims(claims, P, container, "claims", model=model, definitions=defs)
    P.raise_if_any()
    der = derivation if derivation is not None else derive(model, ["lagrange_dalembert", "hamiltonian"])
    env = Env(model, der, Names(model, defs, tuple(equilibria or {})), equilibria=equilibria or {}, seed=seed)
    return check_claims(parsed, env)
