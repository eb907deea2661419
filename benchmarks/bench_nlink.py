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
    t0 = time.perf_counter()
    path = nlink.write_system(n, workdir)
    model = nhstudy.load_system(path)
    eqs = nhstudy.derive(model, ["lagrange_dalembert"]).primary
    t1 = time.perf_counter()
    problem = nhstudy.compile(eqs)
    t2 = time.perf_counter()
    native = None
    if c_backend():
        native = nhstudy.compile(eqs, backend="c")
    t3 = time.perf_counter()
    return problem, native, t1 - t0, t2 - t1, t3 - t2


def c_backend() -> bool:
    from nhstudy.numeric.native import native_unavailable
    return native_unavailable() is None


def kane_side(n, cython: bool, workdir):
    import sympy as sp
    from pydy.codegen.ode_function_generators import generate_ode_function

    t0 = time.perf_counter()
    kane, q, u, constants = nlink.kane_model(n)
    M, F = kane.mass_matrix, kane.forcing
    t1 = time.perf_counter()
    kw = dict(coordinate_derivatives=sp.Matrix(u), mass_matrix=M, constants_arg_type="array",
              specifieds_arg_type="array")
    f_lam = generate_ode_function(F, q, u, constants, generator="lambdify", **kw)
    t2 = time.perf_counter()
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
    return dict(f_lam=f_lam, f_cy=f_cy, kane=t1 - t0, lam=t2 - t1, cy=t3 - t2, names=names)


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
    for n in args.n:
        problem, native, t_derive, t_compile, t_c = nhstudy_side(n, workdir)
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
                   us_ours=us_ours, us_lam=us_lam, us_cy=us_cy, err=err, backend=problem._core.backend)
        rows.append(row)
        print(f"n={n:2d}  derive+compile: nhstudy {row['ours_dc']:6.2f} s (derive {t_derive:.2f} + compile "
              f"{t_compile:.2f})  KanesMethod+lambdify {row['kane_lam']:6.2f} s  KanesMethod+cython "
              f"{row['kane_cy']:6.2f} s  | rhs: nhstudy {us_ours:7.1f} us  pydy-lambdify {us_lam:7.1f} us  "
              f"pydy-cython {us_cy:7.1f} us  nhstudy c {us_c:6.2f} us (build {t_c:.2f} s) "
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
        "Ratios are nhstudy / peer (below 1: nhstudy faster).",
        "nhstudy c: the same equations compiled with backend c (core and unrolled solve as one C",
        "function, numeric/native.py); its build is a whole compile with backend c (the C code written",
        "and built with gcc; no LLVM copy of it is compiled).",
        "",
        "| n | nhstudy derive+compile [s] | Kane+lambdify [s] | ratio | Kane+cython [s] | nhstudy rhs [us] "
        "| PyDy lambdify rhs [us] | ratio | PyDy cython rhs [us] | ratio | nhstudy c build [s] "
        "| nhstudy c rhs [us] | ratio to cython | max rel. diff |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['n']} | {r['ours_dc']:.2f} | {r['kane_lam']:.2f} | {r['ours_dc'] / r['kane_lam']:.2f} | "
            f"{r['kane_cy']:.2f} | {r['us_ours']:.1f} | {r['us_lam']:.1f} | {r['us_ours'] / r['us_lam']:.2f} | "
            f"{r['us_cy']:.1f} | {r['us_ours'] / r['us_cy']:.2f} | {r['c_build']:.2f} | {r['us_c']:.2f} | "
            f"{r['us_c'] / r['us_cy']:.2f} | {r['err']:.1e} |")
    last = rows[-1]
    lines += [
        "",
        f"Targets at n = {last['n']}: rhs no slower than 2x PyDy-cython (measured "
        f"{last['us_ours'] / last['us_cy']:.2f}x with llvm, {last['us_c'] / last['us_cy']:.2f}x with c); "
        f"at most 0.25x PyDy-cython with c at every n (worst {max(r['us_c'] / r['us_cy'] for r in rows):.2f}x); "
        f"derive+compile no slower than 3x KanesMethod+lambdify "
        f"(measured {last['ours_dc'] / last['kane_lam']:.2f}x).",
        "",
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
