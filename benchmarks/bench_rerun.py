"""An unchanged re-run against the cold run of the same study, measured in the same session.

    python benchmarks/bench_rerun.py [STUDY] [--format json]

Each run is a new `nhstudy run` process (what a user waits for, imports included) on a fresh
temporary cache: cold (nothing cached), warm with only the stage cache (NHSTUDY_REPLAY=0: every
stage result looked up on its own, the libraries imported and the study validated), and warm
replayed (nhstudy.pipeline.replay: the stored output folder). Ratios are against the cold run.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _run(study, out, fmt, env):
    t0 = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", "from nhstudy.cli.commands import main; main()", "run", "--quiet",
                           "--format", fmt, "--out", str(out), study], env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if done.returncode not in (0, 1):
        raise SystemExit(f"nhstudy run failed ({done.returncode}): {done.stderr[-2000:]}")
    return wall, json.loads((Path(out) / "results.json").read_text())


def _same(a, b):
    a, b = dict(a), dict(b)
    a.pop("provenance"), b.pop("provenance")
    return a == b


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("study", nargs="?", default="pseudo_rigid_disc")
    ap.add_argument("--format", default="json")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="nhstudy-rerun-bench-"))
    env = {**os.environ, "NHSTUDY_CACHE": str(tmp / "cache")}
    env.pop("NHSTUDY_NO_CACHE", None)
    cold, first = _run(args.study, tmp / "cold", args.format, env)
    stages, second = _run(args.study, tmp / "stages", args.format, {**env, "NHSTUDY_REPLAY": "0"})
    replays = []
    for i in range(3):
        wall, third = _run(args.study, tmp / f"replay{i}", args.format, env)
        replays.append(wall)
    replay = min(replays)
    print(f"`{args.study}`, `--format {args.format}`, each a new process (x86_64, {os.cpu_count()} cores, "
          f"Python {sys.version.split()[0]}):\n")
    print("| run | wall [s] | ratio to cold | results.json equal to the cold one (but provenance) |")
    print("|---|---|---|---|")
    print(f"| cold (the peer: nothing cached) | {cold:.2f} | 1.00 | — |")
    print(f"| warm, stage cache only (`NHSTUDY_REPLAY=0`) | {stages:.2f} | {stages / cold:.3f} | {_same(first, second)} |")
    print(f"| warm, replayed (best of 3) | {replay:.2f} | {replay / cold:.3f} | {_same(first, third)} |")
    print(f"\nreplayed runs: {', '.join(f'{w:.2f}' for w in replays)} s; "
          f"provenance.reused of the last: {third['provenance']['reused']}")


if __name__ == "__main__":
    main()
