"""Ensembles: the batched integration of 100 initial conditions against 100 serial nhstudy runs.

    python benchmarks/bench_ensemble.py [--members 100] [--repeat 2]

For each system, one grid of initial spins (the members of an ensemble entry), integrated
  - serially: nhstudy.simulate.integrate once per member (the path of 100 single simulations), and
  - batched:  nhstudy.simulate.ensemble.integrate_ensemble, one stacked state through rhs_many,
in the same run, the best of --repeat each. Both include what the driver does per step (drift at every
accepted step) and per sample (dense output); neither includes the report stage (CSV, figures). The
table gives the time per initial condition and the ratio serial / batched (above 1: the batch is
faster), the steps (serial: summed over the members; batched: the batch's, shared) and the largest
difference of the final states, relative to rtol * max(1, |x|). Writes benchmarks/ENSEMBLES.md.
"""
from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

CASES = [
    # system, fixed initial values, varied key and range, t_end, method, rtol, atol, samples
    ("rolling_coin", {"x": 0, "y": 0, "theta": 0.1, "psi": 0, "phi": 0, "dot(psi)": 0.3, "dot(theta)": 0},
     ("dot(phi)", 0.5, 4.0), 10.0, "DOP853", 1e-10, 1e-12, 200),
    ("rattleback", {"x": 0, "y": 0, "gamma": 0, "alpha": 0.008726646259971648, "beta": 0.008726646259971648,
                    "dot(alpha)": 0, "dot(beta)": 0}, ("dot(gamma)", -6.0, 6.0), 5.0, "DOP853", 1e-10, 1e-12, 200),
    ("knife_edge", {"x": 0, "y": 0, "phi": 0, "dot(x)": 1}, ("dot(phi)", 0.1, 3.0), 20.0, "RK45", 1e-9, 1e-11,
     200),
]


NOTES = [
    "What the ratio depends on. A serial run pays scipy's Python per step (the stages, the error norm,",
    "the step control: tens of microseconds) and a right-hand side call of ~3 us per state; the batch pays",
    "the Python once per step for all members and ~0.1-0.2 us per member-state in one native call. But the",
    "batch steps as its hardest member at each moment: members that are hard at different times (the",
    "rattleback's reversals) make the batch take more steps than its longest member (the steps column",
    "says how many), so the gain is smaller than the ratio of per-state costs. The final states differ by about",
    "rtol where the motion does not amplify differences (coin, knife edge); the rattleback's spin reversal",
    "does (its steady spin is unstable), so two runs whose every step meets the tolerance end ~1e3 rtol apart.",
    "",
]


def run_case(case, members, repeat):
    from nhstudy import derive, load_system
    from nhstudy.cache import cached_compile
    from nhstudy.simulate import integrate
    from nhstudy.simulate.ensemble import integrate_ensemble, member_initial_states
    from nhstudy.study.load import SimulationSpec
    name, fixed, (key, lo, hi), t_end, method, rtol, atol, samples = case
    eq = derive(load_system(name), ["lagrange_dalembert"]).primary
    problem = cached_compile(eq)
    ms = tuple({**fixed, key: float(v)} for v in np.linspace(lo, hi, members))
    spec = SimulationSpec(name="bench", initial=ms[0], t_end=t_end, method=method, rtol=rtol, atol=atol,
                          samples=samples, members=ms, ensemble={"kind": "grid", "axes": [[key, []]]})
    X0, found = member_initial_states(problem, spec)
    assert not found, found
    single = replace(spec, members=(), ensemble=None)
    serial_t, batch_t = [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        runs = [integrate(problem, single, x0) for x0 in X0]
        serial_t.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        ens = integrate_ensemble(problem, spec, X0)
        batch_t.append(time.perf_counter() - t0)
    ok = all(r.ok for r in runs) and ens.status == "ok"
    diff = max(float(np.max(np.abs(a.X[-1] - b.X[-1])) / (rtol * max(1.0, float(np.max(np.abs(a.X[-1]))))))
               for a, b in zip(runs, ens.members))
    s, b = min(serial_t), min(batch_t)
    return {"system": name, "n": problem.n, "m": problem.m, "members": members, "method": method, "rtol": rtol,
            "t_end": t_end, "varied": f"{key} {lo:g}..{hi:g}", "serial_per_ic_ms": 1e3 * s / members,
            "batched_per_ic_ms": 1e3 * b / members, "ratio": s / b, "serial_steps": sum(r.nsteps for r in runs),
            "max_member_steps": max(r.nsteps for r in runs), "batched_steps": ens.nsteps, "diff_rtol": diff,
            "ok": ok}


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--members", type=int, default=100)
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args(argv)
    rows = []
    head = ("| system (n, m) | method, rtol | members (varied) | serial [ms/IC] | batched [ms/IC] "
            "| ratio serial/batched | steps: serial sum / longest member / batch | max final diff [rtol] |")
    print(head)
    print("|---|---|---|---|---|---|---|---|")
    lines = []
    for case in CASES:
        r = run_case(case, args.members, args.repeat)
        rows.append(r)
        line = (f"| {r['system']} ({r['n']}, {r['m']}) | {r['method']}, {r['rtol']:g} | {r['members']} "
                f"({r['varied']}, t_end {r['t_end']:g}) | {r['serial_per_ic_ms']:.2f} | {r['batched_per_ic_ms']:.2f} | "
                f"{r['ratio']:.1f} | {r['serial_steps']} / {r['max_member_steps']} / {r['batched_steps']} | "
                f"{r['diff_rtol']:.2g} |" + ("" if r["ok"] else " (a run failed)"))
        lines.append(line)
        print(line, flush=True)
    import platform
    text = ["# Ensembles: batched against serial", "",
            f"`python benchmarks/bench_ensemble.py --members {args.members} --repeat {args.repeat}` "
            f"(Python {platform.python_version()}, {platform.machine()}; the best of {args.repeat}, both measured "
            f"in the same run; the machine is shared, so compare ratios, not absolute times).", "",
            head, "|---|---|---|---|---|---|---|---|", *lines, "", *NOTES]
    (ROOT / "benchmarks" / "ENSEMBLES.md").write_text("\n".join(text) + "\n")
    return 0 if all(r["ok"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
