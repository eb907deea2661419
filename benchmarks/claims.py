"""Time the claims engine on the bundled studies: seconds per claim kind and in total.

    python benchmarks/claims.py [STUDY ...]      (default: the four bundled studies with claims)

Each study is loaded, derived and compiled as `nhstudy run` does; equilibria are solved first when
the study has them (value and stability claims read them). Only the claims stage is timed.
"""
from __future__ import annotations

import sys
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DEFAULT = ["knife_edge", "rolling_disk", "cart_pendulum", "pseudo_rigid_disc"]


def time_study(ref):
    from nhstudy import claims
    from nhstudy.core.context import StudyContext
    from nhstudy.derive import derive
    from nhstudy.study.load import load_study
    study = load_study(ROOT / "studies" / f"{ref}.yaml" if "/" not in ref else ref)
    der = derive(study.model, study.formulations)
    ctx = StudyContext(study=study, model=study.model, derivation=der)
    if study.equilibria:
        from nhstudy import equilibria
        ctx.equilibria = equilibria.run(ctx)
    t0 = time.perf_counter()
    recs = claims.run(ctx)
    total = time.perf_counter() - t0
    by_kind = defaultdict(lambda: [0, 0.0])
    for r in recs:
        by_kind[r["kind"]][0] += 1
        by_kind[r["kind"]][1] += r["seconds"]
    return total, recs, dict(by_kind)


def main(argv):
    for ref in argv or DEFAULT:
        total, recs, by_kind = time_study(ref)
        verdicts = {v: sum(r["verdict"] == v for r in recs) for v in ("confirmed", "refuted", "undetermined")}
        print(f"{ref}: {len(recs)} claims in {total:.2f} s  {verdicts}")
        for k, (n, s) in sorted(by_kind.items(), key=lambda kv: -kv[1][1]):
            print(f"    {k:16s} {n:3d} claims  {s:7.2f} s")


if __name__ == "__main__":
    main(sys.argv[1:])
