"""Sweeps against their peers, in one run.

The rolling coin's stability map (studies/rolling_coin_map.yaml: 57 x 19 relative equilibria) three
ways:

  * naive loop: for every row of the grid, build the model at that inertia, compile its co-moving
    system and follow the family (what a script would do without runtime parameters);
  * nhstudy serial: the sweep engine in this process, the co-moving system compiled once with I_a a
    runtime input;
  * nhstudy on a dask LocalCluster with 2 worker processes.

And a Monte Carlo of heavier points: the rattleback's reversals (studies/rattleback_reversals.yaml,
--samples runs of 15 s each) serially and on 2 workers, where the cluster's start-up is paid back.

    python benchmarks/bench_sweeps.py [--rows 19] [--out benchmarks/SWEEPS.md]

Needs dask.distributed (pip install '.[cluster]'). Each result is checked against the serial one
(the same stability at every point, the same located boundaries to 1e-12), or the script exits 1.
Read the ratios, not the absolute times: other work on the machine inflates them all.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import nhstudy  # noqa: E402
from nhstudy.core.context import StudyContext  # noqa: E402
from nhstudy.equilibria.run import _specs, solve_entry  # noqa: E402
from nhstudy.study.load import load_study  # noqa: E402
from nhstudy.sweeps import run as run_sweeps  # noqa: E402


def context(study):
    der = nhstudy.derive(study.model, ["lagrange_dalembert"])
    return StudyContext(study=study, model=study.model, derivation=der, log=lambda m: None)


def naive(study, sweep):
    ctx = context(study)
    spec = next(s for s in _specs(ctx) if s.name == sweep.equilibrium)
    axes = dict(sweep.axes)
    fam = replace(spec.family, values=tuple(axes[sweep.family_axis]))
    spec = replace(spec, family=fam)
    out = {}
    for value in axes["I_a"]:
        model = study.model.with_parameters({"I_a": value})
        eqs = nhstudy.derive(model, ["lagrange_dalembert"]).primary
        rec = solve_entry(model, eqs, spec, model.parameter_values, check_symmetries=False)
        out[value] = rec
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=19)
    ap.add_argument("--samples", type=int, default=20)
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "SWEEPS.md"))
    args = ap.parse_args()
    os.environ.setdefault("NHSTUDY_NO_CACHE", "1")
    study = load_study("rolling_coin_map")
    sweep = study.sweeps[0]
    if args.rows != 19:
        axes = tuple((k, v if k != "I_a" else tuple(v[:args.rows])) for k, v in sweep.axes)
        sweep = replace(sweep, axes=axes)
        study = replace(study, sweeps=(sweep,))
    points = len(dict(sweep.axes)["spin_rate"]) * len(dict(sweep.axes)["I_a"])
    times, results = {}, {}
    t0 = time.perf_counter()
    naive_recs = naive(study, sweep)
    times["naive loop"] = time.perf_counter() - t0
    for label, workers in (("nhstudy serial", 1), ("nhstudy dask, 2 workers", 2)):
        ctx = context(study)
        t0 = time.perf_counter()
        results[label] = run_sweeps(ctx, workers=workers)[sweep.name]
        times[label] = time.perf_counter() - t0
    ref = results["nhstudy serial"]
    ok = True
    for label, rec in results.items():
        same = [p["stability"] for p in rec["points"]] == [p["stability"] for p in ref["points"]]
        b1 = [(b["values"]["I_a"], b["at"]) for b in rec["boundaries"] if b.get("status") == "ok"]
        b0 = [(b["values"]["I_a"], b["at"]) for b in ref["boundaries"] if b.get("status") == "ok"]
        same = same and len(b1) == len(b0) and all(abs(a[1] - b[1]) <= 1e-12 for a, b in zip(b0, b1))
        ok = ok and same
    naive_b = sorted((v, c["at"]) for v, r in naive_recs.items() for c in r["changes"] if c.get("status") == "ok")
    ref_b = sorted((b["values"]["I_a"], b["at"]) for b in ref["boundaries"] if b.get("status") == "ok")
    agree = max((abs(a[1] - b[1]) for a, b in zip(naive_b, ref_b)), default=float("nan"))
    ok = ok and len(naive_b) == len(ref_b) and agree <= 1e-8
    mc_study = load_study("rattleback_reversals")
    mc = replace(mc_study.sweeps[0], samples=args.samples)
    mc_study = replace(mc_study, sweeps=(mc,))
    mc_times, mc_results = {}, {}
    for label, workers in (("serial", 1), ("dask, 2 workers", 2)):
        ctx = context(mc_study)
        t0 = time.perf_counter()
        mc_results[label] = run_sweeps(ctx, workers=workers)[mc.name]
        mc_times[label] = time.perf_counter() - t0
    same_mc = json.dumps(mc_results["serial"]["points"], sort_keys=True) == \
        json.dumps(mc_results["dask, 2 workers"]["points"], sort_keys=True)
    ok = ok and same_mc
    base = times["nhstudy serial"]
    lines = ["# Sweeps: the rolling coin's stability map", "",
             f"{points} relative equilibria ({args.rows} rows of inertia x 57 spin rates), each classified, the "
             f"stability change located in every row; ratios against nhstudy serial (below 1: faster).", "",
             "| run | wall [s] | ratio | points/s |", "|---|---|---|---|"]
    for label, t in times.items():
        lines.append(f"| {label} | {t:.2f} | {t / base:.2f} | {points / t:.0f} |")
    lines += ["", f"Agreement: the same stability at every point and the same boundaries (to 1e-12) in every run; "
                  f"the naive loop's boundaries agree to {agree:.1e}.", "",
              f"The rattleback's reversals, {args.samples} runs of 15 s (the same outcomes serially and on the "
              f"cluster: {same_mc}):", "", "| run | wall [s] | ratio | s per run |", "|---|---|---|---|"]
    for label, t in mc_times.items():
        lines.append(f"| {label} | {t:.2f} | {t / mc_times['serial']:.2f} | {t / args.samples:.2f} |")
    lines += ["",
              f"({platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, nhstudy "
              f"{nhstudy.__version__}; the machine was shared with other work, so read the ratios.)"]
    text = "\n".join(lines) + "\n"
    Path(args.out).write_text(text)
    print(text)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
