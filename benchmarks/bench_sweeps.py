"""Sweeps against their peers, in one run.

1. The Monte Carlo sweep stage of studies/rattleback_reversals.yaml (60 runs of 15 s, DOP853 rtol
   1e-10), in this process: batched (a chunk's samples together in lockstep, the default) against
   ``batch: false`` (one integration per sample, the serial path). Checked: t_first to 1e-6 s, and
   the same status and boolean outcomes (reversed, ever_reversed) for every sample whose outcome is
   determined at the study's tolerance: a sample where the two paths differ is integrated alone
   again at rtol and atol x 1e-2 and 1e-3; if the serial outcome holds at all three tolerances, the
   batched one is wrong (exit 1); if not, the motion is too sensitive for rtol 1e-10 to decide it,
   and the report says so.

2. Backend c (``NHSTUDY_BACKEND=c``): the same Monte Carlo stage with its problems compiled for
   backend c, whose members step in the C step loop one after the other (nhstudy.simulate.native_loop;
   the default there), against the lockstep on the same C right-hand side
   (``native_loop.ENABLED = False``). Checked as in 1.

3. Workers, for the default of ``--workers``: the rolling coin's stability map
   (studies/rolling_coin_map.yaml: 57 x 19 relative equilibria) and a Monte Carlo of heavier points
   (the rattleback, ``--samples`` runs of 15 s, ``batch: false`` so that it is several chunks),
   serially and on a dask LocalCluster of 2 worker processes; and the cluster's fixed cost (its
   start-up, the shared data sent, each worker compiling its equations) measured on a sweep of one
   row of the map (19 points). The switch point is where a cluster of w workers would pay back that
   cost, T_serial > overhead x w / (w - 1) with perfect scaling, and whether 2 workers ran faster
   here at all. Each cluster result is checked against the serial one (the same points bit for bit).

   The naive peer of the map (for every row, build the model at that inertia, compile its co-moving
   system and follow the family: what a script would do without runtime parameters) is timed too,
   its boundaries checked against the engine's to 1e-8.

    python benchmarks/bench_sweeps.py [--samples 20] [--out benchmarks/SWEEPS.md] [--native-only]

``--native-only`` runs 2 alone and puts its section into the existing ``--out`` file in place of its
previous one (the other sections are kept as they were measured).

Needs dask.distributed (pip install '.[cluster]'). Read the ratios, not the absolute times: other
work on the machine inflates them all (wall and this process's CPU seconds are both given).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import nhstudy  # noqa: E402
from nhstudy.core.context import StudyContext  # noqa: E402
from nhstudy.equilibria.run import _specs, solve_entry  # noqa: E402
from nhstudy.simulate import native_loop  # noqa: E402
from nhstudy.study.load import load_study  # noqa: E402
from nhstudy.sweeps import run as run_sweeps  # noqa: E402

BOOLEAN_OUTCOMES = ("reversed", "ever_reversed")


def context(study):
    der = nhstudy.derive(study.model, ["lagrange_dalembert"])
    return StudyContext(study=study, model=study.model, derivation=der, log=lambda m: None)


def with_sweep(study, sweep):
    return replace(study, sweeps=(sweep,))


def timed(study, workers=1):
    """(the sweep's record, wall seconds, this process's CPU seconds) of the study's one sweep."""
    ctx = context(study)
    w0, c0 = time.perf_counter(), time.process_time()
    rec = run_sweeps(ctx, workers=workers)[study.sweeps[0].name]
    return rec, time.perf_counter() - w0, time.process_time() - c0


def naive(study, sweep):
    ctx = context(study)
    spec = next(s for s in _specs(ctx) if s.name == sweep.equilibrium)
    axes = dict(sweep.axes)
    spec = replace(spec, family=replace(spec.family, values=tuple(axes[sweep.family_axis])))
    out = {}
    for value in axes["I_a"]:
        model = study.model.with_parameters({"I_a": value})
        eqs = nhstudy.derive(model, ["lagrange_dalembert"]).primary
        out[value] = solve_entry(model, eqs, spec, model.parameter_values, check_symmetries=False)
    return out


def same_points(a, b) -> bool:
    return json.dumps(a["points"], sort_keys=True) == json.dumps(b["points"], sort_keys=True)


def compare_montecarlo(batched, serial):
    """(indices whose status or boolean outcomes differ, largest |t_first difference| elsewhere)."""
    differ, worst = [], 0.0
    assert [p["index"] for p in batched["points"]] == [q["index"] for q in serial["points"]]
    for p, q in zip(batched["points"], serial["points"]):
        if p["status"] != q["status"] or any(p["outcomes"].get(k) != q["outcomes"].get(k) for k in BOOLEAN_OUTCOMES):
            differ.append(p["index"])
        a, b = p["outcomes"].get("t_first"), q["outcomes"].get("t_first")
        if (a is None) != (b is None):
            differ.append(p["index"])
        elif a is not None:
            worst = max(worst, abs(a - b))
    return sorted(set(differ)), worst


def tighter(study, sweep, index, factors=(1e-2, 1e-3)):
    """The outcomes of sample ``index`` integrated alone at rtol and atol times each factor: whether
    its outcome is determined at the study's tolerance at all."""
    from nhstudy.sweeps import montecarlo_shared
    from nhstudy.sweeps.work import montecarlo_chunk
    out = []
    for f in factors:
        sims = tuple(replace(s, rtol=s.rtol * f, atol=s.atol * f) if s.name == sweep.simulation else s
                     for s in study.simulations)
        shared = montecarlo_shared(context(replace(study, simulations=sims)), replace(sweep, batch=False), f"tight{f}")
        out.append((f, montecarlo_chunk({"indices": [index]}, shared)[0]))
    return out


def montecarlo_stage(lines):
    study = load_study("rattleback_reversals")
    sweep = study.sweeps[0]
    runs = {}
    for label, batch in (("batched (default)", True), ("serial (batch: false)", False)):
        runs[label] = timed(with_sweep(study, replace(sweep, batch=batch)))
    (b, _, _), (s, sw, sc) = runs["batched (default)"], runs["serial (batch: false)"]
    differ, worst = compare_montecarlo(b, s)
    lines += ["# Sweeps", "", "## The Monte Carlo stage of rattleback_reversals: batched against serial", "",
              f"{sweep.samples} runs of {b['t_end']:g} s (DOP853, rtol 1e-10), this process; ratios against "
              f"the serial path (below 1: faster).", "",
              "| path | chunks x samples | wall [s] | ratio | CPU [s] | ratio |", "|---|---|---|---|---|---|"]
    for label, (rec, w, c) in runs.items():
        sm = rec["summary"]
        lines.append(f"| {label} | {sm['chunks']} x {sm['samples_per_chunk']} | {w:.1f} | {w / sw:.2f} | "
                     f"{c:.1f} | {c / sc:.2f} |")
    frac = {k: (b["statistics"][k]["value"], s["statistics"][k]["value"]) for k in BOOLEAN_OUTCOMES}
    lines += ["", f"Outcomes: {sweep.samples - len(differ)} of {sweep.samples} samples have the same status and the "
                  f"same {' / '.join(BOOLEAN_OUTCOMES)} batched and serially (fractions batched, serial: {frac}); "
                  f"t_first differs by at most {worst:.2e} s.", ""]
    ok = worst <= 1e-6
    by_index = {p["index"]: (p, q) for p, q in zip(b["points"], s["points"])}
    for i in differ:
        p, q = by_index[i]
        alone = tighter(study, sweep, i)
        seen = [q["outcomes"]] + [r["outcomes"] for _, r in alone]
        determined = all(o.get(k) == q["outcomes"].get(k) for o in seen for k in BOOLEAN_OUTCOMES)
        ok = ok and not determined           # a difference the serial path itself is sure of: a failure
        lines.append(f"- sample {i} ({', '.join(f'{k} = {v:.6g}' for k, v in p['values'].items())}): batched "
                     f"{p['outcomes']}, serial {q['outcomes']}; alone at tighter tolerances "
                     + "; ".join(f"rtol x {f:g}: {r['outcomes']}" for f, r in alone)
                     + (". The serial path's outcome holds at every tolerance: the batched one is wrong."
                        if determined else ". Its outcome changes with the tolerance of the run itself: not "
                                           "determined at rtol 1e-10 by either path (a sensitive motion)."))
    if differ:
        lines.append("")
    return ok


NATIVE_HEADING = "## Backend c: the members in the C step loop against the lockstep"


def members_alone(study, sweep):
    """((wall, CPU seconds, steps) in the C step loop, the same in lockstep): the members' integration alone."""
    from nhstudy.numeric import compile as compile_problem
    from nhstudy.simulate.initial import initial_problems
    from nhstudy.sweeps import montecarlo_shared
    from nhstudy.sweeps.members import integrate_members
    from nhstudy.sweeps.work import draw_sample
    shared = montecarlo_shared(context(study), sweep, "members")
    problem = compile_problem(shared["equations"], shared["parameters"], backend="c")
    spec = shared["simulation"]
    X0 = [initial_problems(problem, {**spec.initial, **draw_sample(shared["vary"], shared["seed"], i)},
                           project=spec.project)[0] for i in range(sweep.samples)]
    out = []
    for enabled in (True, False):
        native_loop.ENABLED = enabled
        t0, c0 = time.perf_counter(), time.process_time()
        results = integrate_members(problem, spec, X0, shared["time_limit"])
        out.append((time.perf_counter() - t0, time.process_time() - c0, sum(r.nsteps for r in results)))
    native_loop.ENABLED = True
    return out


def native_stage(lines):
    """The Monte Carlo stage with backend c: each member in the C step loop (the default there)
    against the lockstep on the same C right-hand side."""
    study = load_study("rattleback_reversals")
    sweep = study.sweeps[0]
    from nhstudy.sweeps import work
    before = os.environ.get("NHSTUDY_BACKEND")
    os.environ["NHSTUDY_BACKEND"] = "c"
    work._STATE.clear()                   # the chunks' compiled problem (by the sweep's key): for backend c
    try:
        runs = {}
        for label, enabled in (("C step loop, one member after another (default)", True),
                               ("lockstep on the C right-hand side", False)):
            native_loop.ENABLED = enabled
            runs[label] = timed(study)
        members = members_alone(study, sweep)
    finally:
        native_loop.ENABLED = True
        work._STATE.clear()
        if before is None:
            os.environ.pop("NHSTUDY_BACKEND")
        else:
            os.environ["NHSTUDY_BACKEND"] = before
    (n, nw, nc), (k, kw, kc) = runs.values()
    if "C step loop" not in n["summary"]["integration"] or "batched" not in k["summary"]["integration"]:
        print(f"FAIL: the stages integrated as {n['summary']['integration']!r} and {k['summary']['integration']!r}",
              file=sys.stderr)
        return False
    differ, worst = compare_montecarlo(n, k)
    lines += [NATIVE_HEADING, "",
              f"The same stage ({sweep.samples} runs of {n['t_end']:g} s, DOP853, rtol 1e-10) with its problems "
              f"compiled for backend c (`NHSTUDY_BACKEND=c`), this process; ratios against the lockstep on the same "
              f"C right-hand side.", "",
              "| path | wall [s] | ratio | CPU [s] | ratio |", "|---|---|---|---|---|"]
    for label, (rec, w, c) in runs.items():
        lines.append(f"| {label} | {w:.1f} | {w / kw:.2f} | {c:.1f} | {c / kc:.2f} |")
    (tn, cn, sn), (tk, ck, sk) = members
    lines += ["", f"The stage includes what both paths do once (the derivation, the C build, the records). The "
                  f"members' integration alone (`integrate_members` on the same compiled problem, the {sweep.samples} "
                  f"initial states): {tn:.2f} s wall, {cn:.2f} s CPU in the C step loop against {tk:.2f} s and "
                  f"{ck:.2f} s in lockstep ({tn / tk:.3f}x wall, {cn / ck:.3f}x CPU), {sn} and {sk} accepted steps "
                  f"in all."]
    lines += ["", f"Outcomes: {sweep.samples - len(differ)} of {sweep.samples} samples have the same status and the "
                  f"same {' / '.join(BOOLEAN_OUTCOMES)} either way (indices that differ: {differ or 'none'}); "
                  f"t_first differs by at most {worst:.2e} s. Each member takes its own run's steps either way "
                  f"(scipy's step logic; in C, the stages added in another order).", ""]
    return worst <= 1e-6


def workers_stage(lines, samples):
    ok = True
    coin = load_study("rolling_coin_map")
    sweep = coin.sweeps[0]
    points = len(dict(sweep.axes)["spin_rate"]) * len(dict(sweep.axes)["I_a"])
    w0 = time.perf_counter()
    naive_recs = naive(coin, sweep)
    naive_s = time.perf_counter() - w0
    one_row = with_sweep(coin, replace(sweep, axes=tuple((k, v[:1] if k == "I_a" else v) for k, v in sweep.axes)))
    rows = []
    results = {}
    for label, study, n in (("coin map, one row", one_row, len(dict(sweep.axes)["spin_rate"])),
                            ("coin map", coin, points),
                            ("rattleback, batch: false", with_sweep(load_study("rattleback_reversals"), replace(
                                load_study("rattleback_reversals").sweeps[0], samples=samples, batch=False)),
                             samples)):
        serial, s_w, _ = timed(study, 1)
        cluster, c_w, _ = timed(study, 2)
        assert cluster["summary"]["engine"] == "dask", cluster["summary"]
        same = same_points(serial, cluster)
        ok = ok and same
        results[label] = (serial, cluster)
        rows.append((label, n, serial["summary"]["chunks"], s_w, c_w, same))
    overhead = rows[0][4] - rows[0][3]
    ref = results["coin map"][0]
    naive_b = sorted((v, c["at"]) for v, r in naive_recs.items() for c in r["changes"] if c.get("status") == "ok")
    ref_b = sorted((b["values"]["I_a"], b["at"]) for b in ref["boundaries"] if b.get("status") == "ok")
    agree = max((abs(a[1] - b[1]) for a, b in zip(naive_b, ref_b)), default=float("nan"))
    ok = ok and len(naive_b) == len(ref_b) and agree <= 1e-8
    lines += ["## Workers: serial against a dask LocalCluster of 2 worker processes", "",
              "| sweep | points | chunks | serial [s] | 2 workers [s] | ratio | s per point (serial) | same points |",
              "|---|---|---|---|---|---|---|---|"]
    for label, n, chunks, s_w, c_w, same in rows:
        lines.append(f"| {label} | {n} | {chunks} | {s_w:.2f} | {c_w:.2f} | {c_w / s_w:.2f} | {s_w / n:.4f} | {same} |")
    lines += ["", f"The naive loop over the map's rows: {naive_s:.2f} s ({naive_s / rows[1][3]:.2f} x nhstudy "
                  f"serial), its boundaries agreeing to {agree:.1e}.", "",
              f"The cluster's fixed cost (one row's cluster time minus its serial time): {overhead:.1f} s. With "
              f"perfect scaling, w workers pay it back once the serial time exceeds overhead x w / (w - 1): "
              f"{2 * overhead:.1f} s for 2 workers, {4 / 3 * overhead:.1f} s for 4. "
              + ("Here 2 workers were slower on every sweep measured: on this machine no work is heavy enough."
                 if all(c >= s for _, _, _, s, c, _ in rows) else
                 "Here 2 workers were faster on: " + ", ".join(r[0] for r in rows if r[4] < r[3]) + "."), ""]
    return ok


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=20, help="rattleback samples for the workers comparison")
    ap.add_argument("--skip-workers", action="store_true")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "SWEEPS.md"))
    ap.add_argument("--native-only", action="store_true", help="only the backend-c section, into --out")
    args = ap.parse_args()
    os.environ.setdefault("NHSTUDY_NO_CACHE", "1")
    lines = []
    if args.native_only:
        ok = native_stage(lines)
        old = Path(args.out).read_text() if Path(args.out).exists() else ""
        head, _, rest = old.partition(NATIVE_HEADING)
        tail = rest[rest.find("\n## "):] if "\n## " in rest else ""
        if not rest:                        # no section yet: before the workers' (or at the end)
            head, sep, tail = old.partition("## Workers")
            tail = sep + tail
        text = head.rstrip("\n") + "\n\n" + "\n".join(lines) + "\n" + tail.lstrip("\n") if old else "\n".join(lines) + "\n"
        Path(args.out).write_text(text)
        print("\n".join(lines))
        sys.exit(0 if ok else 1)
    ok = montecarlo_stage(lines)
    ok = native_stage(lines) and ok
    if not args.skip_workers:
        ok = workers_stage(lines, args.samples) and ok
    lines += [f"({platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, nhstudy "
              f"{nhstudy.__version__}; the machine was shared with other work, so read the ratios.)"]
    text = "\n".join(lines) + "\n"
    Path(args.out).write_text(text)
    print(text)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
