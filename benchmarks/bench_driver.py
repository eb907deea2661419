"""The simulation driver against scipy's solve_ivp driving PyDy-Cython's right-hand side.

    python benchmarks/bench_driver.py [--n 10] [--repeat 3] [--out benchmarks/DRIVER.md]

The n-link pendulum on a cart, t = 0..10, DOP853, rtol 1e-10, atol 1e-12, 1000 samples, from the
same initial state, in one run:
  * nhstudy: ``nhstudy.simulate.integrate`` on the compiled problem (its driver: dense output once per
    step, drift measured at every accepted step, the energy-work integral carried along), backend
    llvm; with backend c stepped by the Python loop (scipy's solver, ``native_loop.ENABLED = False``);
    and with backend c stepped by the C loop (nhstudy.simulate.native_loop, the default there);
  * the peer: ``scipy.integrate.solve_ivp(method="DOP853", t_eval=...)`` on PyDy's cython
    right-hand side of the same model (KanesMethod, the minimal mass-matrix form), its result copied
    at each call (PyDy reuses one output array, which breaks DOP853's stages);
best wall time of ``--repeat`` each, evaluations of the right-hand side, and the largest difference
of the sampled states (the two integrate the same equations; they differ by the tolerances). Needs
the `bench` extra. Read the ratios, not the absolute numbers.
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
from bench_nlink import kane_side, nhstudy_side  # noqa: E402

import nhstudy  # noqa: E402
from nhstudy.simulate import native_loop  # noqa: E402


def main(argv=None):
    from scipy.integrate import solve_ivp

    from nhstudy.simulate import integrate
    from nhstudy.study.load import SimulationSpec
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "DRIVER.md"))
    args = ap.parse_args(argv)
    n = args.n
    workdir = tempfile.mkdtemp(prefix="nhstudy-bench-")
    problem, native = nhstudy_side(n, workdir)[:2]      # native: backend c, or None
    k = kane_side(n, True, workdir)
    values = nlink.parameter_values(n)
    p = np.array([values[name] for name in k["names"]])
    rng = np.random.default_rng(1)
    x0 = np.concatenate((rng.uniform(-0.3, 0.3, n + 1), np.zeros(n + 1)))
    spec = SimulationSpec(name="bench", initial={}, t_end=10.0, method="DOP853", rtol=1e-10, atol=1e-12,
                          samples=1000)
    t_eval = np.linspace(0.0, 10.0, 1000)
    calls = [0]

    def f(t, x):
        calls[0] += 1
        # a copy: PyDy's cython function returns the same output array at every call, and DOP853
        # keeps its stages, so without one its error estimate is wrong (12x the steps, another path)
        return np.array(k["f_cy"](x, t, p))

    ours_s, c_s, loop_s, peer_s, res, res_c, res_loop, sol = [], [], [], [], None, None, None, None
    for _ in range(args.repeat):          # interleaved, so a busy moment costs both sides alike
        t0 = time.perf_counter()
        res = integrate(problem, spec, x0)
        ours_s.append(time.perf_counter() - t0)
        if native is not None:
            native_loop.ENABLED = False
            t0 = time.perf_counter()
            res_c = integrate(native, spec, x0)
            c_s.append(time.perf_counter() - t0)
            native_loop.ENABLED = True
            t0 = time.perf_counter()
            res_loop = integrate(native, spec, x0)
            loop_s.append(time.perf_counter() - t0)
        calls[0] = 0
        t0 = time.perf_counter()
        sol = solve_ivp(f, (0.0, 10.0), x0, method="DOP853", rtol=1e-10, atol=1e-12, t_eval=t_eval)
        peer_s.append(time.perf_counter() - t0)
    runs = [r for r in (res, res_c, res_loop) if r is not None]
    if not sol.success or any(r.status != "ok" for r in runs):
        print(f"FAIL: a run failed: nhstudy {[(r.status, r.message) for r in runs]}; solve_ivp {sol.message}",
              file=sys.stderr)
        return 1
    if res_loop is not None and (res_c.extra["loop"], res_loop.extra["loop"]) != ("python", "native"):
        print(f"FAIL: the loops were {res_c.extra['loop']} and {res_loop.extra['loop']}", file=sys.stderr)
        return 1
    diff = float(np.abs(res.X - sol.y.T).max())
    diff_c = float(np.abs(res_c.X - sol.y.T).max()) if res_c is not None else None
    diff_loop = float(np.abs(res_loop.X - res_c.X).max()) if res_loop is not None else None
    ours, peer = min(ours_s), min(peer_s)
    text = "\n".join([
        "# The simulation driver: nhstudy vs solve_ivp on PyDy-Cython",
        "",
        f"Measured by `python benchmarks/bench_driver.py` on {platform.machine()} ({os.cpu_count()} cores), "
        f"Python {platform.python_version()}, nhstudy {nhstudy.__version__}, backend {problem._core.backend}. "
        f"The {n}-link pendulum on a cart, t = 0..10, DOP853 rtol 1e-10 atol 1e-12, 1000 samples; best of "
        f"{args.repeat}, interleaved.",
        "",
        "| run | wall [s] | ratio | rhs evaluations |",
        "|---|---|---|---|",
        f"| nhstudy `integrate` (drift at every step, energy-work integral) | {ours:.3f} | {ours / peer:.2f} | "
        f"{res.nfev} |",
    ] + ([f"| the same with backend c (the rhs one C function), the Python loop | {min(c_s):.3f} | "
          f"{min(c_s) / peer:.2f} | {res_c.nfev} |",
          f"| the same with backend c, the C step loop (`extra[\"loop\"] = \"native\"`) | {min(loop_s):.4f} | "
          f"{min(loop_s) / peer:.3f} | {res_loop.nfev} |"] if res_c is not None else []) + [
        f"| `solve_ivp` on PyDy-Cython's rhs (the peer) | {peer:.3f} | 1.00 | {calls[0]} |",
        "",
        f"Largest difference of the sampled states from the peer's: {diff:.1e}"
        + (f" (backend c: {diff_c:.1e})" if diff_c is not None else "") +
        ". Target of issue 11: at most 1.0x the peer."
        + (f" The C step loop against the Python loop on the same C rhs: {res_loop.nsteps} and {res_c.nsteps} "
           f"accepted steps, {res_loop.nfev} and {res_c.nfev} evaluations, samples apart by at most "
           f"{diff_loop:.1e}. Target of issue 26: the C step loop at most 0.2x the peer: "
           f"{min(loop_s) / peer:.3f}x, {'met' if min(loop_s) <= 0.2 * peer else 'NOT met'}."
           if res_loop is not None else " (No C compiler here: the backend c rows are missing.)"),
        "",
    ])
    Path(args.out).write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
