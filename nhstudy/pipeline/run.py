"""`nhstudy run STUDY`: load, derive, compile, simulate, check, and write the report atomically.

    run_study(study_ref, out_dir=None, formats=None, baseline=None, quiet=False) -> RunOutcome

The output directory is checked before any work, built in a sibling staging directory and swapped
in with renames under a lock only when everything has been written (nhstudy.pipeline.outdir), so a run that
fails midway, is interrupted or is killed leaves the previous report intact.
Exit status (DESIGN.md): 0 every check passed; 1 a check or a simulation failed, or a regression
against the baseline; 2 invalid input (raised as InputError before anything is written).
"""
from __future__ import annotations

import csv
import json
import os
import platform
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from .. import __version__
from ..core.boundary import describe as _where
from ..core.context import StudyContext
from ..input.budget import StageTimeout, stage_seconds, time_limit
from ..core.limits import total_reached, total_reason, total_seconds
from ..core.errors import InputError, Problem
from ..input.expr import to_text
from .outdir import check_out_dir, discard, staging_dir, swap_in
from ..core.progress import Progress as _Progress, RunOutcome, default_out_dir

__all__ = ["run_study", "RunOutcome", "default_out_dir", "swap_in"]

EXIT_OK, EXIT_FAILED, EXIT_INPUT = 0, 1, 2


def _versions() -> dict:
    out = {"nhstudy": __version__, "python": platform.python_version()}
    for mod in ("sympy", "scipy", "numpy", "symengine", "matplotlib"):
        try:
            out[mod] = __import__(mod).__version__
        except Exception:  # noqa: BLE001 - optional
            pass
    return out


def _compile(equations, parameters=None, runtime=()):
    from ..cache import cached_compile
    return cached_compile(equations, parameters, runtime=runtime)


# -- records ------------------------------------------------------------------------------------
def _system_record(model, derivation):
    eq = derivation.primary
    return {"name": model.name, "title": model.title, "source": model.source, "file": model.path,
            "coordinates": [s.name for s in eq.q], "declared_coordinates": list(model.coordinates),
            "eliminated": {k: to_text(v) for k, v in eq.eliminated.items()},
            "parameters": [{"name": p.name, "value": p.value, "description": p.description, "unit": p.unit}
                           for p in model.parameters],
            "kinetic": to_text(model.kinetic), "potential": to_text(model.potential), "energy": to_text(eq.energy),
            **({"bodies": model.bodies} if model.bodies else {})}


def _write_csv(path: Path, problem, result, E, err, pos, vel, lam):
    path.parent.mkdir(parents=True, exist_ok=True)
    head = ["t"] + list(problem.state_names) + [f"lambda_{c}" for c in problem.constraint_names] + \
        ["energy", "work", "energy_error"] + [f"phi_{c}" for c in problem.holonomic_names] + \
        [f"residual_{c}" for c in problem.constraint_names]
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(head)
        for i in range(len(result.t)):
            row = [result.t[i], *result.X[i]]
            row += list(lam[i]) if i < len(lam) else [float("nan")] * problem.m
            row += [E[i], result.W[i], err[i], *pos[i], *vel[i]]
            w.writerow([f"{v:.17g}" for v in row])


def _finite(v):
    v = float(v)
    return v if np.isfinite(v) else None


def _simulate_all(ctx, progress, staging: Path):
    from ..checks.drift import balance_note, explicit_time
    from ..simulate.plots import comparison_figure
    study = ctx.study
    records, checks, series = {}, [], {}
    figure_seconds = [0.0]
    timed = explicit_time(ctx.derivation.primary)
    note = balance_note(ctx.derivation.primary)
    for spec in study.simulations:
        if spec.is_ensemble:       # initial: a list or a grid, integrated as one batch
            from ..simulate.ensemble_stage import simulate_ensemble
            records[spec.name], failed, (label, curve), fig = simulate_ensemble(ctx, spec, progress, staging,
                                                                                timed, note)
        else:
            records[spec.name], failed, (label, curve), fig = _simulate_one(ctx, spec, progress, staging,
                                                                            timed, note)
        checks += failed
        series[label] = curve
        figure_seconds[0] += fig
    if len(series) >= 2 and ctx.draw:
        ctx.figures.extend(ctx.stages.figures("comparison", "energy", lambda: comparison_figure(staging, series),
                                              staging, data=ctx.stages.keys_of("simulation"),
                                              depends=[("simulation", n) for n in ctx.stages.keys_of("simulation")]))
    return records, checks, timed, figure_seconds[0]


def _integrate_measured(problem, spec, x0, progress) -> dict:
    """Integrate one simulation and measure its energy and constraint drift and its multipliers."""
    from ..checks.drift import constraint_drift, energy_drift, multipliers_along
    from ..simulate import integrate
    progress.log(f"simulating {spec.name} ({spec.method}, t_end = {spec.t_end:g})")
    res = integrate(problem, spec, x0, progress=progress.bar(spec.name))
    with np.errstate(all="ignore"):   # a motion that blew up: its figures are not finite, and say so
        drift, E, err = energy_drift(problem, res)
        cd, pos, vel = constraint_drift(problem, res)
        lam = multipliers_along(problem, res)
    return {"result": res.to_data(), "drift": drift, "E": E, "err": err, "cd": cd, "pos": pos,
            "vel": vel, "lam": lam}


def _simulate_one(ctx, spec, progress, staging: Path, timed, note):
    """One simulation of a single initial state (or its stored result): (its record, its failed
    check if any, (the label, (t, energy error)) of its comparison curve, its figure seconds)."""
    from ..simulate.plots import simulation_figures
    from ..simulate import SimResult
    problem = ctx.simulations[spec.name]["problem"]
    x0 = ctx.simulations[spec.name]["x0"]
    data, hit = ctx.stages.get("simulation", spec.name, lambda: _integrate_measured(problem, spec, x0, progress),
                               spec=spec, x0=x0, problem=repr(problem),
                               keep=lambda d: not d["result"]["extra"].get("wall_limited"))
    if hit:
        progress.log(f"simulation {spec.name} ({spec.method}, t_end = {spec.t_end:g}): reused from the cache")
    res = SimResult.from_data(data["result"])
    drift, E, err, cd, pos, vel, lam = (data[k] for k in ("drift", "E", "err", "cd", "pos", "vel", "lam"))
    rel_csv = f"simulations/{spec.name}.csv"
    _write_csv(staging / rel_csv, problem, res, E, err, pos, vel, lam)
    t_fig = time.perf_counter()
    if ctx.draw:
        ctx.figures.extend(ctx.stages.figures(
            "simulation", spec.name, lambda: simulation_figures(staging, spec.name, problem, res, err, pos, vel, lam,
                                                              figure=spec.figure),
            staging, data=ctx.stages.key("simulation", spec.name)))
    fig = time.perf_counter() - t_fig
    rec = _simulation_record(spec, problem, res, x0, drift, E, err, cd, rel_csv, timed, note)
    ctx.simulations[spec.name].update({"result": res, "record": rec})
    label = f"{spec.name} ({spec.method}, nfev {res.nfev})"
    failed = []
    if spec.expect_stop:
        failed.append(_expected_stop(spec, res, rec))
        progress.log(f"simulation {spec.name}: {failed[-1]['detail']}")
    elif res.status == "failed":
        progress.log(f"simulation {spec.name} FAILED at t = {res.t_stopped:.6g}: {res.message}")
        failed.append({"name": f"simulation:{spec.name}", "passed": False, "status": "failed",
                       "measured": res.t_stopped, "limit": spec.t_end, "detail": res.message})
    else:
        progress.log(f"  {spec.name}: energy drift {drift:.3g}, constraint drift {cd['max']:.3g}, "
                     f"nfev {res.nfev}")
    return rec, failed, (label, (res.t, err)), fig


def _expected_stop(spec, res, rec) -> dict:
    """The simulation:NAME check of a run meant to stop (``expect_stop``): passed when it stopped for
    that reason (its record says stopped_as_expected), failed when it reached t_end or failed otherwise."""
    stopped = res.status == "failed" and res.extra.get("stopped_by") == spec.expect_stop
    rec["stopped_as_expected"] = stopped
    if stopped:
        detail = f"stopped at t = {res.t_stopped:.6g} as expected (expect_stop: {spec.expect_stop}): {res.message}"
    elif res.status == "failed":
        detail = (f"expected to stop at a {spec.expect_stop.replace('_', ' ')}; it failed otherwise at "
                  f"t = {res.t_stopped:.6g}: {res.message}")
    else:
        detail = f"expected to stop at a {spec.expect_stop.replace('_', ' ')}; it reached t_end = {spec.t_end:g}"
    return {"name": f"simulation:{spec.name}", "passed": stopped, "status": "passed" if stopped else "failed",
            "measured": res.t_stopped if res.status == "failed" else float(res.t[-1]), "limit": spec.t_end,
            "detail": detail}


def _simulation_record(spec, problem, res, x0, drift, E, err, cd, rel_csv, timed, note) -> dict:
    """The results.json record of one simulation of a single initial state."""
    from ..checks.drift import energy_growth
    from ..simulate.stepdrift import drift_where
    rec = {"status": res.status, "method": res.method, "nfev": res.nfev, "njev": res.njev,
           "nsteps": res.nsteps, "wall_s": round(res.wall_s, 4), "t_end": spec.t_end,
           "t_stop": float(res.t[-1]), "samples": len(res.t), "stabilize": spec.stabilize,
           "rtol": spec.rtol if spec.method != "nhrattle" else None,
           "atol": spec.atol if spec.method != "nhrattle" else None,
           "step": res.step, "energy_drift": _finite(drift), "constraint_drift": _finite(cd["max"]),
           "position_drift": _finite(cd["position"]), "velocity_drift": _finite(cd["velocity"]),
           "energy_initial": _finite(E[0]), "work_final": _finite(res.W[-1]),
           "energy_growth": energy_growth(res.t, err),
           "initial": dict(zip(problem.state_names, map(float, x0))),
           "parameters": dict(spec.parameters), "csv": rel_csv,
           "message": res.message or "reached t_end", "energy_quantity": problem.equations.energy_kind,
           "drift_measured_at": drift_where(res)}
    if spec.checks:
        rec["checks"] = dict(spec.checks)
    if timed:
        rec["energy_note"] = (f"{timed}: E - E(0) - W is reported as measured, without a pass/fail")
    elif note:
        rec["energy_note"] = note
    if res.status == "failed":
        rec["t_stopped"] = res.t_stopped
    for k in ("newton_iterations", "jacobian_updates", "coordinate_singularity"):
        if res.extra.get(k) is not None:
            rec[k] = res.extra[k]
    if spec.expect_stop:
        rec["expect_stop"] = spec.expect_stop
    return rec


def _solutions(ctx, progress, staging):
    from ..simulate.plots import solution_figure
    from ..simulate import SimResult
    study = ctx.study
    out = {}
    closed = {}          # the closed-form accelerations, derived once, on the first solution not reused
    for spec in study.solutions:
        data, hit = ctx.stages.get("solution", spec.name, lambda spec=spec: _solution(ctx, spec, progress, closed),
                                   spec=spec, seed=ctx.seed, keep=lambda d: not d["volatile"])
        rec = data["record"]
        res = SimResult.from_data(data["result"])
        out[spec.name] = rec
        if ctx.draw:
            ctx.figures.extend(ctx.stages.figures("solution", spec.name,
                                                  lambda: solution_figure(staging, spec.name, res, data["err"]),
                                                  staging, data=ctx.stages.key("solution", spec.name)))
        progress.log(f"  {spec.name}: residual {rec['symbolic_residual']} ({rec.get('residual_method')}), "
                     f"max error {data['max_err']:.3g}"
                     + (f" ({res.status}: {res.message})" if res.status != "ok" else "")
                     + (" (reused from the cache)" if hit else ""))
    return out


def _closed_form_accelerations(ctx, closed):
    """(accelerations or None, the limit reached or None), derived once per run. Whether they are
    formed is decided by derive's size gate (closed_form_gate), never by a clock; --time-limit
    stays a safety cap, and reaching it is a limit reached, not a verdict."""
    if "acc" not in closed:
        from ..derive import calculate_accelerations
        from ..derive.closed_form import SingularClosedForm, closed_form_gate
        closed["acc"], closed["late"] = None, None
        if closed_form_gate(ctx.derivation.primary) is None:
            try:
                with time_limit(stage_seconds(), "the closed-form accelerations", stage=True):
                    closed["acc"] = calculate_accelerations(ctx.derivation.primary)
            except SingularClosedForm:
                pass
            except StageTimeout as exc:
                closed["late"] = str(exc)
    return closed["acc"], closed["late"]


def _solution_residual(ctx, spec, closed):
    """(the residual record of one closed form, whether --time-limit stopped it)."""
    from ..checks.solutions import symbolic_residual
    try:
        acc, late = _closed_form_accelerations(ctx, closed)
        if late:
            raise StageTimeout(late)
        with time_limit(stage_seconds(), f"the residual of {spec.name}", stage=True):
            return symbolic_residual(ctx.derivation.primary, spec, acc, model=ctx.model, seed=ctx.seed), False
    except StageTimeout as exc:
        return {"symbolic_residual": "limit reached", "entries": {}, "at_constants": None, "holds_for": None,
                "general_residual": None, "method": "none", "limit_reached": True,
                "note": f"limit reached (--time-limit): {exc}; the closed form is compared with the simulation "
                        f"only (solution_error)"}, True


def _solution(ctx, spec, progress, closed) -> dict:
    """One closed-form solution: its residual and its simulation against the formula."""
    from ..simulate import integrate
    from ..simulate.initial import initial_problems
    from ..checks.solutions import closed_form_state, solution_error
    from ..simulate.spec import SimulationSpec
    problem = ctx.problem
    progress.log(f"solution {spec.name}: substituting into the equations")
    sym_rec, volatile = _solution_residual(ctx, spec, closed)   # stopped by --time-limit: not stored
    x0 = closed_form_state(problem, spec, [0.0])[0]
    init = dict(zip(problem.state_names, x0))
    _, issues = initial_problems(problem, init)
    sim = SimulationSpec(name=f"solution_{spec.name}", initial=init, t_end=spec.t_end, method=spec.method,
                         rtol=spec.rtol, atol=spec.atol, samples=spec.samples)
    res = integrate(problem, sim, x0)
    max_err, ref, err = solution_error(problem, spec, res)
    rec = {"symbolic_residual": sym_rec["symbolic_residual"], "residual_entries": sym_rec["entries"],
           "residual_at_constants": sym_rec["at_constants"], "max_error": _finite(max_err),
           "t_end": spec.t_end, "method": spec.method, "status": res.status, "nfev": res.nfev,
           "constants": dict(spec.constants), "expr": {k: to_text(v) for k, v in spec.expr.items()},
           "initial": {k: float(v) for k, v in init.items()}, "holds_for": sym_rec["holds_for"],
           "general_residual": sym_rec["general_residual"], "description": spec.description,
           "residual_method": sym_rec.get("method")}
    for k in ("note", "limit_reached"):
        if k in sym_rec:
            rec[k] = sym_rec[k]
    if issues:
        rec["initial_note"] = "; ".join(p.message for p in issues)
    if res.status != "ok":
        rec["message"] = res.message
    # past a time limit: depends on the machine, not stored
    volatile = volatile or bool(res.extra.get("wall_limited"))
    return {"record": rec, "result": res.to_data(), "err": err, "max_err": max_err, "volatile": volatile}


def _agreement_reference(ctx):
    """The state the random admissible states of the formulation comparison are drawn around."""
    if ctx.study.simulations:
        return np.asarray(ctx.simulations[ctx.study.simulations[0].name]["x0"], dtype=float)
    return np.concatenate((np.full(ctx.problem.n, 0.5), np.zeros(ctx.problem.n)))


def _agreement(ctx, x_ref):
    from ..checks.drift import formulation_agreement
    from ..simulate import random_admissible_states
    from ..derive import NotApplicable, is_numeric
    from ..numeric.bracket import numeric_bracket
    der = ctx.derivation
    out = {}
    for name, status in der.status.items():
        out[name] = {"status": status}
    problems = {}
    for name, status in der.status.items():
        numeric = is_numeric(status)     # evaluated at the states themselves (the bracket past its symbolic size)
        if name not in der.equations and not numeric:
            continue
        if name not in ctx.problems:
            # the study's values explicitly: a formulation's own parameter_values could be stale
            values = ctx.model.parameter_values
            try:
                ctx.problems[name] = (numeric_bracket(ctx.model, values) if numeric else
                                      _compile(der.equations[name], values))
            except NotApplicable as exc:
                out[name]["status"] = f"not_applicable: {exc}"
                continue
            except Exception as exc:  # noqa: BLE001 - an optional formulation that cannot be compiled is recorded
                out[name]["status"] = f"failed: it could not be {'evaluated' if numeric else 'compiled'}: {_where(exc)}"
                continue
        problems[name] = ctx.problems[name]
    if len(problems) < 2:
        if "lagrange_dalembert" in out:
            out["lagrange_dalembert"]["max_disagreement"] = 0.0
        return out, None
    states = [x for _, x in random_admissible_states(ctx.problem, 8, ctx.seed, around=x_ref)]
    dis = formulation_agreement(problems, states)
    for name, v in dis.items():
        out[name]["max_disagreement"] = v
        out[name]["states"] = len(states)
    return out, (max(dis.values()) if states else None)


# -- the pipeline -------------------------------------------------------------------------------
def _prepare(study, progress):
    """Derive, compile and solve every initial state; InputError (exit 2) before any work is written."""
    from ..cache import cached_derive
    from ..cache.stages import StageCache
    from ..simulate.initial import simulation_initial_states
    timings = {}
    t0 = time.perf_counter()
    progress.log(f"deriving {study.model.name} ({', '.join(study.formulations or ['all formulations'])})")
    der = cached_derive(study.model, study.formulations)
    timings["derive"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    progress.log(f"compiling the equations ({timings['derive']:.1f} s to derive)")
    values = study.model.parameter_values
    problem = _compile(der.primary, values)
    ctx = StudyContext(study=study, model=study.model, derivation=der, problem=problem,
                       problems={"lagrange_dalembert": problem}, log=progress.log, stages=StageCache(study))
    states, issues = simulation_initial_states(
        study, der.primary, lambda params, runtime: _compile(der.primary, params, runtime=runtime), problem)
    ctx.simulations.update(states)
    timings["compile"] = time.perf_counter() - t0
    if issues:
        raise InputError(issues)
    return ctx, timings


def run_study(study_ref, out_dir=None, formats=None, baseline=None, quiet=False, stream=None,
              command=None, workers=None, scheduler=None, replay=True, loaded_at=None) -> RunOutcome:
    """Run a study (a path or a bundled study's name). Raises InputError for invalid input.

    ``loaded_at`` (a ``time.perf_counter()`` reading: the command line passes when nhstudy began to
    load) makes the time from then to the first stage the run's ``startup`` timing.

    An unchanged run (the same files, formats and nhstudy) is replayed from the cache
    (nhstudy.pipeline.replay) unless ``replay`` is false; a run whose every stage was stored is
    stored for that."""
    from .replay import replay_run, run_inputs, store_run
    from ..study.load import load_study
    replay_key = run_inputs(study_ref, formats, baseline)
    if replay and (done := replay_run(replay_key, out_dir, quiet, stream, command)) is not None:
        return done
    if formats and "pdf" in formats:           # asked for explicitly: no run whose PDF cannot be made
        from ..report.pdf import pdf_available
        if reason := pdf_available():
            raise InputError([Problem("--format", "pdf", reason)])
    progress = _Progress(quiet, stream)
    started = datetime.now(timezone.utc).isoformat(timespec="seconds")
    t0 = time.perf_counter()
    study = load_study(study_ref)
    base = None
    if baseline is not None:
        try:
            base = json.loads(Path(baseline).read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise InputError([Problem(str(baseline), "", "baseline results.json not found")]) from None
        except (OSError, ValueError) as exc:
            raise InputError([Problem(str(baseline), "", f"cannot be read as JSON: {exc}")]) from None
    timings = {} if loaded_at is None else {"startup": t0 - loaded_at}
    timings["load"] = time.perf_counter() - t0
    formats = tuple(formats) if formats else study.formats
    out_dir = check_out_dir(out_dir if out_dir is not None else default_out_dir(study),
                            inputs=(study.path, study.system_path))
    progress.log(f"study {study.title} ({study.path}) -> {out_dir}")
    ctx, t_prep = _prepare(study, progress)
    timings.update(t_prep)
    staging = staging_dir(out_dir)
    try:
        ctx.sweep_options = {"workers": workers, "scheduler": scheduler, "out_dir": out_dir}
        outcome = _run(ctx, study, staging, progress, timings, formats, base, started, command, baseline)
        if _replayable(ctx, outcome, replay_key):
            store_run(replay_key, staging, outcome.exit_code)
        swap_in(staging, out_dir)
        if study.sweeps:
            from ..sweeps import clear_checkpoints
            clear_checkpoints(out_dir)      # the report holds them now
    except BaseException as exc:
        discard(staging, out_dir, exc)      # a full disk is an OutputFault (exit 2), not a bug
        raise
    outcome.out_dir = out_dir
    _evict_cache()
    from ..report.summary import shown_summary
    progress.summary(shown_summary(outcome.results, out_dir, outcome.files, outcome.exit_code, quiet))
    return outcome


def _run(ctx, study, staging, progress, timings, formats, base, started, command, baseline_path=None):
    ctx.out_dir = staging
    ctx.draw = bool({"html", "pdf"} & set(formats))     # json alone: no figure is drawn
    equations = _equations_record(ctx, study, staging, timings)
    predraw = _start_predrawing(ctx, staging, formats, equations[1])
    try:
        sims, checks, timed = _simulate_stage(ctx, progress, staging, timings)
        sols = _solutions_stage(ctx, progress, staging, timings)
        forms, agreement = _formulations_stage(ctx, study, progress, timings)
        records, section_errors = {}, {}
        not_run = {}                     # stages left out when the run's total time limit was reached
        symmetries = _symmetries_stage(ctx, study, progress, timings, not_run, section_errors)
        _analyses_stage(ctx, study, staging, progress, timings, records, section_errors, not_run)
        checks += _study_checks(study, sims, sols, timed, agreement, records, symmetries, section_errors)
        passed = all(c["passed"] is not False for c in checks)
        results = _results_record(ctx, study, timings, started, command, passed, checks, forms, sims, sols,
                                  symmetries, records, section_errors, equations)
        exit_code = _exit_code(results, passed, not_run, base, baseline_path, progress)
        files = _write_outputs(ctx, results, staging, formats, progress, before_pdf=predraw)
    finally:
        if predraw is not None:
            predraw.stop()
    return RunOutcome(exit_code, staging, results, files)


def _equations_record(ctx, study, staging, timings):
    """(the derivation's record, the equations' record with the files of those too large to typeset,
    written into ``staging``)."""
    from ..derive.record import derivation_record, latex_blocks, write_equation_files
    from ..report.sections import MAX_LATEX, MAX_OPS, MAX_TEXT
    der = ctx.derivation
    t0 = time.perf_counter()
    (derivation, blocks), _ = ctx.stages.get(
        "equations", "all", lambda: (derivation_record(der), latex_blocks(der, max_ops=MAX_OPS)),
        formulations=study.formulations, status=der.status, max_ops=MAX_OPS)
    equations = write_equation_files(blocks, staging, MAX_OPS, MAX_LATEX, MAX_TEXT)
    timings["equations"] = time.perf_counter() - t0
    return derivation, equations


def _start_predrawing(ctx, staging, formats, equations):
    """For a run with a PDF, a process drawing its formulas while the run computes
    (nhstudy.report.predraw): the equations' now, each claim's once decided; None otherwise."""
    if "pdf" not in formats:
        return None
    from ..report.predraw import start_predrawing
    predraw = start_predrawing(staging)
    if predraw is not None:
        predraw.add({"equations": equations})
        ctx.on_record = lambda section, record: predraw.add({section: [record]})
    return predraw


def _simulate_stage(ctx, progress, staging, timings):
    """Every simulation: (their records, their failed checks, the explicit time dependence or None)."""
    t0 = time.perf_counter()
    sims, checks, timed, fig_s = _simulate_all(ctx, progress, staging)
    timings["figures"] = fig_s
    timings["simulate"] = time.perf_counter() - t0 - fig_s
    return sims, checks, timed


def _solutions_stage(ctx, progress, staging, timings):
    """Every closed-form solution: their records."""
    t0 = time.perf_counter()
    sols = _solutions(ctx, progress, staging)
    timings["solutions"] = time.perf_counter() - t0
    return sols


def _formulations_stage(ctx, study, progress, timings):
    """The formulations compared at random admissible states: (their records, the largest disagreement)."""
    t0 = time.perf_counter()
    progress.log("comparing the formulations at random admissible states")
    x_ref = _agreement_reference(ctx)
    (forms, agreement), hit = ctx.stages.get(
        "formulations", "all", lambda: _agreement(ctx, x_ref), formulations=study.formulations,
        status=ctx.derivation.status, x_ref=x_ref, seed=ctx.seed)
    if hit:
        progress.log("  the comparison reused from the cache")
    timings["formulations"] = time.perf_counter() - t0
    return forms, agreement


def _symmetries_stage(ctx, study, progress, timings, not_run, section_errors):
    """The declared symmetries and invariants verified: their record, or None (none declared, past
    the total time limit (into ``not_run``) or failed (into ``section_errors``))."""
    from ..checks.study import symmetries_record
    symmetries = None
    if (study.model.symmetries or study.model.invariants) and _past_total(not_run, "symmetries", progress):
        pass
    elif study.model.symmetries or study.model.invariants:
        t0 = time.perf_counter()
        progress.log("verifying the declared symmetries and invariants")
        try:
            with time_limit(stage_seconds(), "verifying the symmetries and invariants", stage=True):
                symmetries, hit = ctx.stages.get("symmetries", "all", lambda: symmetries_record(study),
                                                 equilibria=study.equilibria)
        except (Exception, StageTimeout) as exc:  # noqa: BLE001 - keep the work done so far; the run exits 1
            section_errors["symmetries"] = _where(exc)
            progress.log(f"symmetries FAILED: {section_errors['symmetries']}")
        else:
            if hit:
                progress.log("  reused from the cache")
                _remember_symmetries(study.model, symmetries)
            for name, rec in symmetries["symmetries"].items():
                if not rec["verified"]:
                    word = "FAILED" if rec["asserted"] else "does not hold at the study's parameter values"
                    progress.log(f"  symmetry {name} {word}: {rec['detail']}")
        timings["symmetries"] = time.perf_counter() - t0
    return symmetries


def _remember_symmetries(model, record) -> None:
    """The symmetry checks of a record read back from the cache, kept for the equilibria stage's
    warnings (which ask the same question: each symmetry is checked once per run)."""
    from ..checks.symmetry import remember_check
    for name, rec in record.get("symmetries", {}).items():
        remember_check(model, name, rec, model.parameter_values)


def _analyses_stage(ctx, study, staging, progress, timings, records, section_errors, not_run):
    """The equilibria, the sweeps and the claims, in that order, their records into ``records``."""
    from ..study.load import section_module
    for section in ("equilibria", "sweeps", "claims"):
        if (study.sweeps if section == "sweeps" else getattr(study, section) is not None) and \
                _past_total(not_run, section, progress):
            continue
        if section == "sweeps":          # after the equilibria (a sweep grids one), before the claims
            if study.sweeps:
                t0 = time.perf_counter()
                _sweeps(ctx, progress, records, section_errors)
                timings["sweeps"] = time.perf_counter() - t0
            continue
        raw = getattr(study, section)
        if raw is None:
            continue
        mod = section_module(section)
        t0 = time.perf_counter()
        _analysis_section(ctx, section, mod, raw, staging, progress, records, section_errors)
        timings[section] = time.perf_counter() - t0


def _analysis_section(ctx, section, mod, raw, staging, progress, records, section_errors):
    """One section (the equilibria or the claims) run by its module ``mod``, its record into ``records``."""
    n = len(raw) if isinstance(raw, list) else 0
    progress.log(f"{section}" + (f" ({n} {'entry' if n == 1 else 'entries'})" if n and section == "equilibria"
                                 else f" ({n} to check)" if n else ""))
    ctx.log = progress.transient if section == "claims" else progress.log
    try:
        records[section] = mod.run(ctx)
    except (Exception, StageTimeout) as exc:  # noqa: BLE001 - keep the work done so far; the run exits 1
        message = _where(exc)
        progress.log(f"{section} FAILED: {message}")
        records[section] = {} if section == "equilibria" else []
        section_errors[section] = message
    ctx.log = progress.log
    progress._end_bar()
    if section == "equilibria":
        ctx.equilibria = records[section]
        _drop_stability_strips(ctx, staging)


def _study_checks(study, sims, sols, timed, agreement, records, symmetries, section_errors) -> list:
    """The checks after the simulations' own: drift, solutions, formulations, claims, symmetries, stages."""
    from ..checks.study import claim_checks, symmetry_checks
    checks = _drift_checks(study, sims, timed) + _solution_checks(study, sols)
    if "formulation_agreement" in study.checks and agreement is not None:
        checks.append(_check("formulation_agreement", agreement, study.checks["formulation_agreement"]))
    checks += claim_checks(records.get("claims"))
    checks += symmetry_checks(symmetries)
    for section, message in section_errors.items():
        checks.append({"name": f"{section}:run", "passed": False, "status": "failed", "measured": None,
                       "limit": None, "detail": f"the {section} stage stopped with an error: {message}"})
    return checks


def _drift_checks(study, sims, timed) -> list:
    """The energy and constraint drift checks of every simulation."""
    checks = []
    for name, rec in sims.items():
        limits = {**study.checks, **rec.get("checks", {})}      # a simulation's own thresholds win
        # a failed simulation never passes a check on what it did not compute: its own
        # simulation:NAME check fails, and its drift checks are not applicable
        failed = None if rec["status"] == "ok" or rec.get("stopped_as_expected") else (
            f"the simulation {rec['status']} at t = {rec['t_stop']:.6g} ({rec['message']}); its drift is not a pass")
        if "energy_drift" in limits:
            checks.append(_check(f"energy_drift:{name}", rec["energy_drift"], limits["energy_drift"],
                                 applicable=not timed and failed is None,
                                 note=failed or rec.get("energy_note")))
        if "constraint_drift" in limits:
            checks.append(_check(f"constraint_drift:{name}", rec["constraint_drift"], limits["constraint_drift"],
                                 applicable=failed is None, note=failed))
    return checks


def _solution_checks(study, sols) -> list:
    """The symbolic residual and the simulated error checks of every closed-form solution."""
    checks = []
    for name, rec in sols.items():
        if rec.get("limit_reached"):      # stopped by --time-limit: a limit reached, not a verdict
            checks.append({"name": f"solution_residual:{name}", "passed": None, "status": "not_applicable",
                           "limit_reached": True, "measured": None, "limit": 0.0, "detail": rec.get("note", "")})
        else:
            ok = rec["symbolic_residual"] == "0"
            checks.append({"name": f"solution_residual:{name}", "passed": bool(ok),
                           "status": "passed" if ok else "failed", "measured": rec["residual_at_constants"],
                           "limit": 0.0, "detail": f"residual {rec['symbolic_residual']} "
                                                   f"({rec.get('residual_method') or 'symbolic'})"})
        checks.append(_check(f"solution_error:{name}", rec["max_error"], study.solution_error))
    return checks


def _results_record(ctx, study, timings, started, command, passed, checks, forms, sims, sols,
                    symmetries, records, section_errors, equations) -> dict:
    """The results.json record of the run; ``equations``: (derivation record, equations record)."""
    der = ctx.derivation
    derivation, equations = equations
    files = [{"role": "study", "path": study.path, "sha256": study.sha256},
             {"role": "system", "path": os.path.normpath(study.model.path), "sha256": study.model.sha256}]
    results = {
        "schema": 1, "nhstudy_version": __version__,
        "study": {"title": study.title, "file": study.path, "sha256": study.sha256, "name": study.name},
        "provenance": {"command": command or f"nhstudy run {study.path}", "started": started,
                       "timings": {k: round(v, 4) for k, v in timings.items()}, "versions": _versions(),
                       "files": files, "seed": ctx.seed, "backend": repr(ctx.problem),
                       "reused": ctx.stages.record()},
        "system": _system_record(study.model, der),
        "parameters": study.model.parameter_values,
        "passed": passed,
        "checks": checks,
        "constraints": {k: v for k, v in der.constraints.items() if not k.startswith("__")},
        "formulations": forms,
        "equations": equations,
        "derivation": derivation,
        "simulations": sims,
        "solutions": sols,
    }
    if symmetries is not None:
        results["symmetries"] = symmetries["symmetries"]
        results["invariants"] = symmetries["invariants"]
    if "equilibria" in records:
        results["equilibria"] = records["equilibria"]
    if "sweeps" in records:
        results["sweeps"] = records["sweeps"]
    if "claims" in records:
        results["claims"] = records["claims"]
    if section_errors:
        results["errors"] = dict(section_errors)
    if len(sims) >= 2:
        results["cost_note"] = ("cost is counted in nfev: evaluations of a compiled function of the equations at "
                                "one state (one right-hand side for scipy's methods; for nhrattle every force, "
                                "mass-matrix or constraint evaluation counts as one)")
    results["figures"] = ctx.figures
    return results


def _exit_code(results, passed, not_run, base, baseline_path, progress) -> int:
    """The run's exit status: the total time limit reached and the comparison with the baseline
    recorded into ``results``."""
    exit_code = EXIT_OK if passed else EXIT_FAILED
    if not_run or total_reached():       # a limit reached, never a verdict: exit 2, what was not run said
        results["limit_reached"] = {"limit": "--total-time-limit", "seconds": total_seconds(), "not_run": not_run}
        progress.log(f"the run reached its total time limit ({total_seconds():g} s, --total-time-limit)"
                     + (f"; not run: {', '.join(not_run)}" if not_run else ""))
        exit_code = EXIT_INPUT
    if base is not None:
        from ..report.compare import compare_results
        comp = compare_results(base, results, baseline_path=str(baseline_path))
        results["comparison"] = comp.to_record()
        if comp.regressed:
            exit_code = EXIT_FAILED
            progress.log("regression against the baseline")
    return exit_code


def _write_outputs(ctx, results, staging, formats, progress, before_pdf=None) -> list:
    """The reports asked for and results.json written into ``staging``: their file names.
    ``before_pdf`` (a nhstudy.report.predraw.Predrawer) is stopped just before the PDF is typeset:
    it draws on while the HTML is written."""
    reused = ctx.stages.summary()
    if reused:
        progress.log(reused)
    text = json.dumps(_jsonable(results), indent=2, allow_nan=False)    # fails early on a bad record
    written, report_s, reused_reports = {}, {}, set()
    records = json.loads(text)      # the reports are rendered from the records, as a replay renders them
    _clean_figures(staging)
    for fmt in ("html", "pdf"):
        if fmt in formats:
            from ..report import write_report
            if fmt == "pdf" and before_pdf is not None:
                before_pdf.stop()        # what it drew is in the cache of drawings the PDF reads
            progress.log(f"writing report.{fmt}" + (" (WeasyPrint: the longest step for a long report)"
                                                    if fmt == "pdf" else ""))
            t0 = time.perf_counter()
            written.update(write_report(records, staging, {fmt}, on_message=progress.warn, reused=reused_reports))
            report_s[f"report_{fmt}"] = round(time.perf_counter() - t0, 4)
    if "pdf" in written:    # provenance.reused.report_pdf: typeset by this run, or the stored PDF of the same report
        results["provenance"]["reused"]["report_pdf"] = {"reused": int("pdf" in reused_reports),
                                                         "computed": int("pdf" not in reused_reports)}
        if "pdf" in reused_reports:
            progress.log("report.pdf reused from the cache: the same report typeset before by the same code")
    if written:     # results.json last, with the report's own timings (the same in the HTML and the PDF)
        results["provenance"]["timings"].update(report_s)
        text = json.dumps(_jsonable(results), indent=2, allow_nan=False)
    (staging / "results.json").write_text(text + "\n", encoding="utf-8")
    if "junit" in formats:          # one test case per check, claim and change against the baseline
        from ..report.ci import junit_xml
        (staging / "junit.xml").write_text(junit_xml(json.loads(text)), encoding="utf-8")
    return [Path(written[f]).name for f in ("html", "pdf") if f in written] + ["results.json"] + \
        (["junit.xml"] if "junit" in formats else [])


def _clean_figures(staging: Path) -> None:
    """Every SVG figure file as the figure allow-list keeps it (nhstudy.core.svgsafe: what a replay or a
    cached figure writes back), so that a run's files are the same whether drawn or reused."""
    from ..core.svgsafe import SvgRefused, clean_svg
    for path in sorted((staging / "figures").glob("*.svg")):
        try:
            path.write_text(clean_svg(path.read_text(encoding="utf-8")), encoding="utf-8")
        except (SvgRefused, OSError, UnicodeDecodeError):
            pass            # left as drawn: the report names a figure it cannot read


def _replayable(ctx, outcome, replay_key) -> bool:
    """Whether the run may be replayed for the same inputs: every stage result stored (none
    depends on the machine), the derivation complete, no section failed, and the study read is
    the one the key hashed."""
    from ..cache import timed_out
    return (replay_key is not None and "limit_reached" not in outcome.results and not ctx.stages.unstored and not timed_out(ctx.derivation)
            and "errors" not in outcome.results and not ctx.study.sweeps
            and replay_key["files"].get("study") == ctx.study.sha256
            and replay_key["files"].get("system") == ctx.model.sha256)


def _evict_cache():
    """Keep the cache within NHSTUDY_CACHE_MAX (least recently used entries first)."""
    from ..cache import keep_within_limit
    keep_within_limit()


def _sweeps(ctx, progress, records, section_errors):
    """The study's sweeps (serially, or on dask.distributed), their records into ``records``."""
    from ..sweeps import checkpoint_root, default_workers
    from ..sweeps import run as run_sweeps
    opts = getattr(ctx, "sweep_options", {}) or {}
    scheduler = opts.get("scheduler") or os.environ.get("NHSTUDY_SCHEDULER") or None
    workers, why = (opts["workers"], "--workers") if opts.get("workers") else default_workers(ctx.study)
    progress.log(f"sweeps ({len(ctx.study.sweeps)}): " + (f"on the dask scheduler {scheduler}" if scheduler else
                                                           f"{workers} worker process(es) ({why})"))
    try:
        records["sweeps"] = run_sweeps(ctx, workers=workers, scheduler=scheduler,
                                       checkpoint=checkpoint_root(opts.get("out_dir") or ctx.out_dir))
    except Exception as exc:  # noqa: BLE001 - keep the work done so far; the run exits 1
        section_errors["sweeps"] = _where(exc)
        progress.log(f"sweeps FAILED: {section_errors['sweeps']}")
        records["sweeps"] = {}
    ctx.sweeps = records["sweeps"]


def _drop_stability_strips(ctx, staging):
    """One stability chart per family: the report's (max Re λ per branch over a coloured strip).
    nhstudy.equilibria also draws ``<name>_stability`` (branch 0 only, no eigenvalue values); a
    figure titled "stability" would make the report leave out its own, so that one is dropped."""
    keep = []
    for f in ctx.figures:
        if f.get("section") == "equilibria" and str(f.get("key", "")).endswith("_stability"):
            for rel in (f.get("svg"), f.get("png")):
                if rel:
                    (staging / rel).unlink(missing_ok=True)
        else:
            keep.append(f)
    ctx.figures[:] = keep


def _past_total(not_run, stage, progress) -> bool:
    """Whether the run's total time limit is reached; if so ``stage`` is recorded as not run."""
    if not total_reached():
        return False
    not_run[stage] = total_reason()
    progress.log(f"{stage}: {not_run[stage]}")
    return True


def _check(name, measured, limit, applicable=True, note=None):
    from ..checks.drift import check_record
    return check_record(name, measured, limit, applicable=applicable, note=note)


def _jsonable(v):
    if isinstance(v, dict):
        return {str(k): _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, (np.floating, float)):
        f = float(v)
        return f if np.isfinite(f) else None
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.bool_):
        return bool(v)
    if isinstance(v, Path):
        return str(v)
    return v
