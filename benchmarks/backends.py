"""Which backend compiles the numeric problem best: compile time and rhs time per backend.

    python benchmarks/backends.py

symengine Lambdify with LLVM ('llvm') or its own evaluator ('lambda'), and sympy.lambdify with
numpy ('numpy', the fallback without symengine), on bundled systems and the n-link pendulum.
"""
from __future__ import annotations

import sys
import tempfile
import time
import timeit
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

import nlink  # noqa: E402

import nhstudy  # noqa: E402
from nhstudy.numeric import available_backends  # noqa: E402
from nhstudy.numeric.native import native_unavailable  # noqa: E402


def best_us(f):
    timer = timeit.Timer(f)
    number, _ = timer.autorange()
    return min(timer.repeat(5, number)) / number * 1e6


def main():
    tmp = tempfile.mkdtemp()
    cases = [("rolling_disk", HERE.parent / "systems" / "rolling_disk.yaml"),
             ("pseudo_rigid_disc", HERE.parent / "systems" / "pseudo_rigid_disc.yaml")]
    cases += [(f"nlink_{n}", nlink.write_system(n, tmp)) for n in (2, 6, 10)]
    lines = ["# Compile backends", "", "Measured by `python benchmarks/backends.py` (rhs and Jacobian: one "
             "evaluation, best of 5).", "", "| system | backend | compile [s] | rhs [us] | jacobian [us] |",
             "|---|---|---|---|---|"]
    for line in lines:
        print(line)
    for name, path in cases:
        eq = nhstudy.derive(nhstudy.load_system(path), ["lagrange_dalembert"]).primary
        ref = None
        for backend in available_backends() + (("c",) if native_unavailable() is None else ()):
            t0 = time.perf_counter()
            p = nhstudy.compile(eq, backend=backend)
            t_c = time.perf_counter() - t0
            rng = np.random.default_rng(0)
            x = rng.uniform(0.5, 1.0, 2 * p.n)
            if ref is None:
                ref = p.rhs(0.0, x)
            assert np.allclose(p.rhs(0.0, x), ref, rtol=1e-12, atol=1e-12)
            p.jacobian(0.0, x)
            lines.append(f"| {name} | {backend} | {t_c:.3f} | {best_us(lambda: p.rhs(0.0, x)):.1f} | "
                         f"{best_us(lambda: p.jacobian(0.0, x)):.1f} |")
            print(lines[-1], flush=True)
    (HERE / "BACKENDS.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
