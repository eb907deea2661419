"""Sweeps: parameter grids of equilibria and Monte Carlo ensembles of simulations, run serially or on
dask.distributed, resumable (the study's ``sweeps:``; DESIGN.md).

    spec.py      the entries, validated          records.py   outcomes of a trajectory (final(...) ...)
    plan.py      chunk sizes, --workers' default  engine.py    chunks: serial or dask, checkpoints, retries
    work.py      what one chunk does (on a worker)  members.py   a chunk's simulations, batched or alone
    plots.py     stability map, heat map, histograms

results.json ``sweeps.<name>``:
    kind "equilibrium": axes, family_axis, points [{values: {axis: value}, status, max_real, stability,
        reason}], boundaries [{values: {parameter axes}, at, from, to}] (the located stability changes
        along the family axis), summary
    kind "montecarlo": points [{values: {varied}, status, outcomes: {record: value}, reason}],
        statistics {record: {kind: fraction, value, ci95, n} | {kind: numeric, mean, std, min, max,
        n, histogram}}, summary
plus the full data as CSV beside the report (``sweeps/<name>.csv``).
"""
from __future__ import annotations

import csv
import hashlib
import json
import math
import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..core.limits import capped_seconds
from .engine import dask_available, run_chunks
from .members import integration_mode
from .plan import ROWS_PER_CHUNK, default_workers, samples_per_chunk
from .spec import EquilibriumSweep, MonteCarloSweep, parse_sweeps

__all__ = ["parse_sweeps", "run", "EquilibriumSweep", "MonteCarloSweep", "wilson_interval", "checkpoint_root",
           "dask_available", "default_workers", "montecarlo_shared"]



def wilson_interval(k: int, n: int, z: float = 1.959963984540054) -> tuple:
    """The 95 % Wilson score interval of a binomial fraction k/n."""
    if n == 0:
        return (math.nan, math.nan)
    p = k / n
    d = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / d
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, centre - half), min(1.0, centre + half))


def checkpoint_root(out_dir: Path) -> Path:
    """Where finished chunks are kept until the report is in place: beside the output directory
    (a run that is killed loses its staging directory, not its finished chunks)."""
    out_dir = Path(out_dir)
    return out_dir.parent / f".{out_dir.name}.sweeps"


def _describe(ctx, sweep) -> dict:
    """Exactly what a sweep's result depends on, in a stable text form (no object addresses)."""
    if sweep.kind == "equilibrium":
        from ..equilibria.run import _specs
        spec = next(s for s in _specs(ctx) if s.name == sweep.equilibrium)
        return {"kind": sweep.kind, "equilibrium": repr(spec), "family_axis": sweep.family_axis,
                "axes": [[k, list(v)] for k, v in sweep.axes], "time_limit": sweep.time_limit}
    sim = next(s for s in ctx.study.simulations if s.name == sweep.simulation)
    return {"kind": sweep.kind, "simulation": repr(sim), "samples": sweep.samples, "vary": list(sweep.vary),
            "records": dict(sweep.texts), "seed": sweep.seed, "t_end": sweep.t_end, "time_limit": sweep.time_limit,
            "batch": sweep.batch, "samples_per_chunk": samples_per_chunk(sweep, sim)}


def _key(ctx, sweep) -> str:
    from .. import __version__
    from ..cache import code_fingerprint
    doc = {"system": ctx.model.sha256, "parameters": ctx.model.parameter_values,
           "sweep": _describe(ctx, sweep), "seed": ctx.seed, "nhstudy": __version__,
           "code": code_fingerprint(("input", "derive", "numeric", "equilibria", "simulate", "sweeps"))}
    return hashlib.sha256(json.dumps(doc, sort_keys=True, default=str).encode()).hexdigest()


def run(ctx, *, workers: int = 1, scheduler: str | None = None, checkpoint: Path | None = None,
        stop_after: int | None = None) -> dict:
    """Every sweep of the study; figures go to ``ctx.figures``, CSVs beside the report."""
    out = {}
    for sweep in ctx.study.sweeps:
        ctx.log(f"sweep {sweep.name} ({sweep.kind})")
        key = _key(ctx, sweep)
        folder = checkpoint / f"{sweep.name}-{key[:16]}" if checkpoint is not None else None
        if sweep.kind == "equilibrium":
            rec = _equilibrium(ctx, sweep, key, folder, workers, scheduler, stop_after)
        else:
            rec = _montecarlo(ctx, sweep, key, folder, workers, scheduler, stop_after)
        s = rec["summary"]
        ctx.log(f"  {sweep.name}: {s['points']} points, {s['ok']} ok, {s['failed']} failed"
                + (f", {s['no_solution']} without a solution" if "no_solution" in s else "")
                + (f"; {s['reused_chunks']} of {s['chunks']} chunks reused from an interrupted run"
                   if s["reused_chunks"] else "") + f" ({s['engine']}, {s['workers']} worker(s))")
        if ctx.out_dir is not None:
            rec["csv"] = _write_csv(ctx.out_dir, sweep, rec)
            if getattr(ctx, "draw", True):
                from .plots import plot_sweep
                ctx.figures.extend(plot_sweep(rec, sweep.name, ctx.out_dir, units=_units(ctx, sweep),
                                              figure=sweep.figure))
        out[sweep.name] = rec
    return out


def _units(ctx, sweep) -> dict:
    """{axis: unit} of a sweep's axes: the parameters' units from the system file, the family's own."""
    units = {p.name: p.unit for p in ctx.model.parameters if p.unit}
    if sweep.kind == "equilibrium" and sweep.family_axis is not None:
        from ..equilibria.run import _specs, family_unit
        spec = next((s for s in _specs(ctx) if s.name == sweep.equilibrium), None)
        if spec is not None and spec.family is not None and family_unit(ctx.model, spec.family):
            units[sweep.family_axis] = family_unit(ctx.model, spec.family)
    return units


def _progress(ctx, name):
    def show(done, total):
        ctx.log(f"  {name}: {done}/{total} chunks")
    return show if getattr(ctx, "verbose_chunks", False) else None


def _equilibrium(ctx, sweep, key, folder, workers, scheduler, stop_after):
    from ..equilibria.run import _specs
    spec = next(s for s in _specs(ctx) if s.name == sweep.equilibrium)
    axes = dict(sweep.axes)
    params = sweep.parameter_axes
    rows = [dict(zip([k for k, _ in params], combo)) for combo in _product([v for _, v in params])]
    family_values = list(axes[sweep.family_axis]) if sweep.family_axis is not None else None
    shared = {"key": key, "model": ctx.model, "equations": ctx.derivation.primary, "spec": spec,
              "parameters": dict(ctx.model.parameter_values), "runtime": tuple(k for k, _ in params),
              "family_axis": sweep.family_axis, "family_values": family_values, "time_limit": capped_seconds(sweep.time_limit)}
    chunks = [{"rows": rows[i:i + ROWS_PER_CHUNK]} for i in range(0, len(rows), ROWS_PER_CHUNK)]
    from .work import equilibrium_chunk
    results, engine = run_chunks(equilibrium_chunk, chunks, shared, key=key, checkpoint=folder, workers=workers,
                                 scheduler=scheduler, progress=_progress(ctx, sweep.name), stop_after=stop_after)
    points, boundaries, errors = [], [], []
    for chunk in results:
        for row in chunk:
            for p in row["points"]:
                values = dict(row["row"])
                if sweep.family_axis is not None:
                    values = {sweep.family_axis: p["family"], **values}
                points.append({"values": values, "status": p["status"], "max_real": p["max_real"],
                               "stability": p["stability"], **({"reason": p["reason"]} if p["reason"] else {})})
            for c in row["changes"]:
                boundaries.append({"values": dict(row["row"]), **c})
            if row.get("error"):
                errors.append({"values": dict(row["row"]), "error": row["error"]})
    statuses = [p["status"] for p in points]
    summary = {"points": len(points), "ok": statuses.count("ok"), "failed": statuses.count("failed"),
               "no_solution": statuses.count("no_solution"),
               "stable": sum(p["stability"] == "spectrally_stable" for p in points),
               "unstable": sum(p["stability"] == "unstable" for p in points),
               "boundaries": sum(b.get("status") == "ok" for b in boundaries),
               "chunks": engine["chunks"], "reused_chunks": engine["reused"], "engine": engine["engine"],
               "workers": engine.get("workers", 1)}
    if "note" in engine:
        summary["note"] = engine["note"]
    return {"kind": "equilibrium", "equilibrium": sweep.equilibrium, "family_axis": sweep.family_axis,
            "axes": {k: list(v) for k, v in sweep.axes}, "time_limit": sweep.time_limit, "points": points,
            "boundaries": boundaries, "errors": errors, "summary": summary}


def _product(lists):
    out = [()]
    for values in lists:
        out = [o + (v,) for o in out for v in values]
    return out


def montecarlo_shared(ctx, sweep, key) -> dict:
    """What every chunk of the Monte Carlo ``sweep`` is sent (nhstudy.sweeps.work.montecarlo_chunk):
    the equations, the simulation (with the sweep's t_end), the draws, the records."""
    sim = next(s for s in ctx.study.simulations if s.name == sweep.simulation)
    if sweep.t_end is not None:
        sim = replace(sim, t_end=sweep.t_end)
    q = ctx.model.quantities
    records = []
    for name, rec in sweep.records:       # named quantities written out before the records travel
        exprs = tuple(q.expand(e) for e in rec.exprs) if q is not None else rec.exprs
        records.append((name, replace(rec, exprs=exprs)))
    seed = sweep.seed if sweep.seed is not None else ctx.seed
    return {"key": key, "equations": ctx.derivation.primary, "parameters": {**ctx.model.parameter_values,
                                                                            **sim.parameters},
            "simulation": sim, "vary": sweep.vary, "records": tuple(records), "seed": seed,
            "time_limit": capped_seconds(sweep.time_limit),      # per point, never past --time-limit
            "stage_seconds": capped_seconds(math.inf),           # --time-limit itself: a chunk's cap
            "batch": sweep.batch}


def _montecarlo(ctx, sweep, key, folder, workers, scheduler, stop_after):
    shared = montecarlo_shared(ctx, sweep, key)
    sim, records, seed = shared["simulation"], shared["records"], shared["seed"]
    indices = list(range(sweep.samples))
    per_chunk = samples_per_chunk(sweep, sim)
    chunks = [{"indices": indices[i:i + per_chunk]} for i in range(0, len(indices), per_chunk)]
    from .work import montecarlo_chunk
    results, engine = run_chunks(montecarlo_chunk, chunks, shared, key=key, checkpoint=folder, workers=workers,
                                 scheduler=scheduler, progress=_progress(ctx, sweep.name), stop_after=stop_after)
    points = [p for chunk in results for p in chunk]
    statistics = {}
    for name, rec in records:
        vals = [p["outcomes"].get(name) for p in points if p["status"] == "ok"]
        vals = [v for v in vals if v is not None]
        if rec.boolean:
            k = sum(1 for v in vals if v)
            lo, hi = wilson_interval(k, len(vals))
            statistics[name] = {"kind": "fraction", "value": k / len(vals) if vals else None, "count": k,
                                "n": len(vals), "ci95": [lo, hi], "expression": rec.text}
        else:
            arr = np.array([v for v in vals if isinstance(v, (int, float)) and math.isfinite(v)], float)
            st = {"kind": "numeric", "n": int(arr.size), "missing": len(vals) - int(arr.size) + sum(
                1 for p in points if p["status"] == "ok" and p["outcomes"].get(name) is None), "expression": rec.text}
            if arr.size:
                counts, edges = np.histogram(arr, bins=min(30, max(5, int(np.sqrt(arr.size)))))
                st.update(mean=float(arr.mean()), std=float(arr.std(ddof=1)) if arr.size > 1 else 0.0,
                          min=float(arr.min()), max=float(arr.max()),
                          histogram={"edges": [float(e) for e in edges], "counts": [int(c) for c in counts]})
            statistics[name] = st
    statuses = [p["status"] for p in points]
    summary = {"points": len(points), "ok": statuses.count("ok"), "failed": statuses.count("failed"),
               "chunks": engine["chunks"], "reused_chunks": engine["reused"], "engine": engine["engine"],
               "workers": engine.get("workers", 1), "seed": seed,
               "integration": integration_mode(sim, sweep.batch, native=_native_backend()),
               "samples_per_chunk": per_chunk}
    if "note" in engine:
        summary["note"] = engine["note"]
    return {"kind": "montecarlo", "simulation": sweep.simulation, "samples": sweep.samples,
            "vary": [{"name": n, "distribution": k, "parameters": list(a)} for n, k, a in sweep.vary],
            "records": dict(sweep.texts), "t_end": sim.t_end, "time_limit": sweep.time_limit,
            "points": points, "statistics": statistics, "summary": summary}


def _native_backend() -> bool:
    """Whether the chunks' problems are compiled for backend c (nhstudy.sweeps.work compiles them
    for the default backend), so that their members step in C."""
    from ..numeric.backend import default_backend
    from ..simulate import native_loop
    return native_loop.ENABLED and default_backend() == "c"


def _write_csv(out_dir: Path, sweep, rec) -> str:
    rel = f"sweeps/{sweep.name}.csv"
    path = Path(out_dir) / rel
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        if rec["kind"] == "equilibrium":
            axes = list(rec["axes"])
            w.writerow(axes + ["status", "stability", "max_real", "reason"])
            for p in rec["points"]:
                w.writerow([p["values"].get(a) for a in axes] + [p["status"], p["stability"] or "",
                                                                 "" if p["max_real"] is None else repr(p["max_real"]),
                                                                 p.get("reason", "")])
        else:
            varied = [v["name"] for v in rec["vary"]]
            outs = list(rec["records"])
            w.writerow(["index"] + varied + ["status"] + outs + ["reason"])
            for p in rec["points"]:
                w.writerow([p["index"]] + [repr(p["values"][v]) for v in varied] + [p["status"]]
                           + ["" if p["outcomes"].get(o) is None else p["outcomes"][o] for o in outs]
                           + [p.get("reason", "")])
    return rel


def clear_checkpoints(out_dir: Path):
    """Remove the finished-chunk checkpoints once the report is in place."""
    root = checkpoint_root(out_dir)
    if root.is_dir():
        shutil.rmtree(root, ignore_errors=True)
