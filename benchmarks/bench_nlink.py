"""nhstudy against sympy.physics.mechanics KanesMethod and PyDy on the n-link pendulum on a cart.

    python benchmarks/bench_nlink.py [--n 2 4 6 8 10] [--out benchmarks/RESULTS.md] [--no-cython]

For each n, in one run:
  * derive+compile: nhstudy (write the system file, load_system, derive Lagrange-d'Alembert,
    compile) against KanesMethod (build the model, kanes_equations) + PyDy's generate_ode_function
    with its lambdify backend, and with its cython backend (C compilation included);
  * rhs microseconds per evaluation: nhstudy NumericProblem.rhs against PyDy's lambdify and cython
    rhs functions (the minimal-mass-matrix form [3], solved with numpy.linalg.solve by PyDy);
  * agreement: the right-hand sides agree to 1e-9 (relative to max(1, |rhs|)) at random states,
    or the script exits 1.
Needs the `bench` extra (pip install '.[bench]'). Times are CPU-independent wall clock on this
machine: read the ratios, not the absolute numbers.
"""
from __future__ import annotations

import argparse
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import nlink  # noqa: E402
from timing import interleaved_microseconds  # noqa: E402

import nhstudy  # noqa: E402


def nhstudy_side(n, workdir):
    t0, c0 = time.perf_counter(), time.process_time()
    path = nlink.write_system(n, workdir)
    model = nhstudy.load_system(path)
    eqs = nhstudy.derive(model, ["lagrange_dalembert"]).primary
    t1 = time.perf_counter()
    problem = nhstudy.compile(eqs)
    t2, c2 = time.perf_counter(), time.process_time()
    native = None
    if c_backend():
        native = nhstudy.compile(eqs, backend="c")
    t3 = time.perf_counter()
    return problem, native, t1 - t0, t2 - t1, t3 - t2, c2 - c0


def c_backend() -> bool:
    from nhstudy.numeric.native import native_unavailable
    return native_unavailable() is None


def kane_side(n, cython: bool, workdir):
    import sympy as sp
    from pydy.codegen.ode_function_generators import generate_ode_function

    t0, c0 = time.perf_counter(), time.process_time()
    kane, q, u, constants = nlink.kane_model(n)
    M, F = kane.mass_matrix, kane.forcing
    t1 = time.perf_counter()
    kw = dict(coordinate_derivatives=sp.Matrix(u), mass_matrix=M, constants_arg_type="array",
              specifieds_arg_type="array")
    f_lam = generate_ode_function(F, q, u, constants, generator="lambdify", **kw)
    t2, c2 = time.perf_counter(), time.process_time()
    f_cy, t3 = None, t2
    if cython:
        cwd = os.getcwd()
        os.chdir(workdir)          # PyDy's cython generator writes its sources in the working directory
        try:
            f_cy = generate_ode_function(F, q, u, constants, generator="cython", **kw)
        finally:
            os.chdir(cwd)
        t3 = time.perf_counter()
    names = [str(c) for c in constants]
    return dict(f_lam=f_lam, f_cy=f_cy, kane=t1 - t0, lam=t2 - t1, cy=t3 - t2, cpu_lam=c2 - c0, names=names)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[2, 4, 6, 8, 10])
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "RESULTS.md"))
    ap.add_argument("--no-cython", action="store_true")
    ap.add_argument("--states", type=int, default=20, help="random states for the agreement check")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(0)
    rows, worst = [], 0.0
    workdir = tempfile.mkdtemp(prefix="nhstudy-bench-")
    # one untimed round of both sides at n = 1 first, so that neither side's first row pays its imports
    # (sympy, scipy, sympy.physics.mechanics, PyDy's generators, Cython) or symengine's LLVM start-up
    nhstudy_side(1, workdir)
    kane_side(1, not args.no_cython, workdir)
    for n in args.n:
        problem, native, t_derive, t_compile, t_c, cpu_dc = nhstudy_side(n, workdir)
        k = kane_side(n, not args.no_cython, workdir)
        values = nlink.parameter_values(n)
        p = np.array([values[name] for name in k["names"]])
        # agreement at random states (state order: x, th1..thn, then the velocities, for both)
        err = 0.0
        for _ in range(args.states):
            x = rng.uniform(-1.5, 1.5, 2 * (n + 1))
            t = float(rng.uniform(0, 1))
            ours = problem.rhs(t, x)
            scale = max(1.0, np.abs(ours).max())
            theirs = [f(x, t, p) for f in (k["f_lam"], k["f_cy"]) if f is not None]
            if native is not None:
                theirs.append(native.rhs(t, x))
            for other in theirs:
                err = max(err, np.abs(ours - other).max() / scale)
        worst = max(worst, err)
        x = rng.uniform(-1.5, 1.5, 2 * (n + 1))
        calls = {"ours": lambda: problem.rhs(0.0, x), "lam": lambda: k["f_lam"](x, 0.0, p)}
        if k["f_cy"] is not None:
            calls["cy"] = lambda: k["f_cy"](x, 0.0, p)
        if native is not None:
            calls["c"] = lambda: native.rhs(0.0, x)
        us = interleaved_microseconds(calls)
        us_ours, us_lam = us["ours"], us["lam"]
        us_cy, us_c = us.get("cy", float("nan")), us.get("c", float("nan"))
        row = dict(n=n, ours_dc=t_derive + t_compile, ours_d=t_derive, ours_c=t_compile, c_build=t_c, us_c=us_c,
                   kane=k["kane"], kane_lam=k["kane"] + k["lam"], kane_cy=k["kane"] + k["cy"],
                   us_ours=us_ours, us_lam=us_lam, us_cy=us_cy, err=err, backend=problem._core.backend,
                   cpu_dc=cpu_dc, cpu_lam=k["cpu_lam"])
        rows.append(row)
        print(f"n={n:2d}  derive+compile: nhstudy {row['ours_dc']:6.2f} s (derive {t_derive:.2f} + compile "
              f"{t_compile:.2f})  KanesMethod+lambdify {row['kane_lam']:6.2f} s  KanesMethod+cython "
              f"{row['kane_cy']:6.2f} s  | rhs: nhstudy {us_ours:7.1f} us  pydy-lambdify {us_lam:7.1f} us  "
              f"pydy-cython {us_cy:7.1f} us  nhstudy c {us_c:6.2f} us (build {t_c:.2f} s) "
              f"| CPU: nhstudy {cpu_dc:.2f} s, KanesMethod+lambdify {k['cpu_lam']:.2f} s "
              f"| max rel. difference {err:.1e}", flush=True)
    text = render(rows, args)
    Path(args.out).write_text(text)
    print(text)
    if worst > 1e-9:
        print(f"FAIL: nhstudy and PyDy right-hand sides differ by {worst:.2e} > 1e-9", file=sys.stderr)
        return 1
    return 0


def render(rows, args) -> str:
    import pydy
    import sympy
    import symengine
    lines = [
        "# n-link pendulum on a cart: nhstudy vs KanesMethod / PyDy",
        "",
        f"Measured by `python benchmarks/bench_nlink.py` on {platform.machine()} ({os.cpu_count()} cores), "
        f"Python {platform.python_version()}, sympy {sympy.__version__}, symengine {symengine.__version__}, "
        f"pydy {pydy.__version__}, nhstudy {nhstudy.__version__}, backend {rows[0]['backend']}.",
        "",
        "derive+compile: nhstudy = write the system file + load_system + derive (Lagrange-d'Alembert) + compile;",
        "KanesMethod = build the sympy.physics.mechanics model + kanes_equations, then PyDy's",
        "generate_ode_function (lambdify, or cython including the C build). rhs: one evaluation of the",
        "state derivative, the best of 9 rounds in which every right-hand side is timed in turn.",
        "Ratios are nhstudy / peer (below 1: nhstudy faster). CPU: the same derive+compile in process CPU",
        "seconds (time.process_time; both sides are single-threaded there), which other work on the machine",
        "disturbs less than the wall clock.",
        "nhstudy c: the same equations compiled with backend c (core and unrolled solve as one C",
        "function, numeric/native.py); its build is a whole compile with backend c (the C code written",
        "and built with gcc; no LLVM copy of it is compiled).",
        "",
        "| n | nhstudy derive+compile [s] | Kane+lambdify [s] | ratio | CPU: nhstudy [s] | CPU: Kane+lambdify [s] "
        "| CPU ratio | Kane+cython [s] | nhstudy rhs [us] "
        "| PyDy lambdify rhs [us] | ratio | PyDy cython rhs [us] | ratio | nhstudy c build [s] "
        "| nhstudy c rhs [us] | ratio to cython | max rel. diff |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['n']} | {r['ours_dc']:.2f} | {r['kane_lam']:.2f} | {r['ours_dc'] / r['kane_lam']:.2f} | "
            f"{r['cpu_dc']:.2f} | {r['cpu_lam']:.2f} | {r['cpu_dc'] / r['cpu_lam']:.2f} | "
            f"{r['kane_cy']:.2f} | {r['us_ours']:.1f} | {r['us_lam']:.1f} | {r['us_ours'] / r['us_lam']:.2f} | "
            f"{r['us_cy']:.1f} | {r['us_ours'] / r['us_cy']:.2f} | {r['c_build']:.2f} | {r['us_c']:.2f} | "
            f"{r['us_c'] / r['us_cy']:.2f} | {r['err']:.1e} |")
    last = rows[-1]
    worst = max(rows, key=lambda r: r["ours_dc"] / r["kane_lam"])
    ratio = worst["ours_dc"] / worst["kane_lam"]
    worst_cpu = max(rows, key=lambda r: r["cpu_dc"] / r["cpu_lam"])
    ratio_cpu = worst_cpu["cpu_dc"] / worst_cpu["cpu_lam"]
    lines += [
        "",
        "Each side ran once untimed at n = 1 before the first row (imports, symengine's LLVM start-up).",
        "",
        f"Targets at n = {last['n']}: rhs no slower than 2x PyDy-cython (measured "
        f"{last['us_ours'] / last['us_cy']:.2f}x with llvm, {last['us_c'] / last['us_cy']:.2f}x with c); "
        f"at most 0.25x PyDy-cython with c at every n (worst {max(r['us_c'] / r['us_cy'] for r in rows):.2f}x). "
        f"derive+compile at most 1.0x KanesMethod+lambdify at every n: {'met' if ratio <= 1.0 else 'not met'} "
        f"(worst {ratio:.2f}x, at n = {worst['n']}); in CPU seconds {'met' if ratio_cpu <= 1.0 else 'not met'} "
        f"(worst {ratio_cpu:.2f}x, at n = {worst_cpu['n']}).",
    ]
    for label, ours_key, kane_key in (("wall clock", "ours_dc", "kane_lam"), ("CPU seconds", "cpu_dc", "cpu_lam")):
        grown = growth(rows, ours_key, kane_key)
        if grown is not None:
            lo, hi, ours, kane = grown
            lines.append(f"Growth of derive+compile over n = {lo}..{hi} ({label}, least-squares fit of log time on "
                         f"log n): nhstudy n^{ours:.2f}, KanesMethod+lambdify n^{kane:.2f}: no steeper than Kane's "
                         f"{'met' if ours <= kane else 'not met'}.")
    lines.append("")
    return "\n".join(lines)


def growth(rows, ours_key="ours_dc", kane_key="kane_lam", start=10):
    """(first n, last n, nhstudy exponent, Kane exponent) of derive+compile ~ n^p fitted over the rows
    with n >= start, or None with fewer than two such rows."""
    use = [r for r in rows if r["n"] >= start]
    if len(use) < 2:
        return None
    logn = np.log([r["n"] for r in use])
    ours = np.polyfit(logn, np.log([r[ours_key] for r in use]), 1)[0]
    kane = np.polyfit(logn, np.log([r[kane_key] for r in use]), 1)[0]
    return use[0]["n"], use[-1]["n"], float(ours), float(kane)


if __name__ == "__main__":
    sys.exit(main())
