"""Time the equilibria stage on the bundled studies: compile, continuation and eigenvalues per entry.

    python benchmarks/equilibria.py [STUDY ...]   (default: pseudo_rigid_disc, rolling_coin,
                                                    rolling_disk, knife_edge)

Each study is loaded and derived (Lagrange-d'Alembert only: the equilibria stage uses nothing else);
only ``solve_entry`` is timed (compile of the co-moving system + continuation + reduced spectra).
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DEFAULT = ["pseudo_rigid_disc", "rolling_coin", "rolling_disk", "knife_edge"]


def time_study(ref):
    from nhstudy.derive import derive
    from nhstudy.equilibria import solve_entry, validate
    from nhstudy.core.errors import Document, Problems
    from nhstudy.study.load import load_study
    study = load_study(ROOT / "studies" / f"{ref}.yaml" if "/" not in ref else ref)
    eqs = derive(study.model, ["lagrange_dalembert"]).primary
    P = Problems(Document(Path(study.path), study.equilibria, {}))
    rows = []
    for spec in validate(study.equilibria or [], P, model=study.model):
        t0 = time.perf_counter()
        rec = solve_entry(study.model, eqs, spec, study.model.parameter_values)
        wall = time.perf_counter() - t0
        ok = sum(p["status"] == "ok" for p in rec["points"])
        rows.append((ref, spec.name, len(rec["points"]), ok, wall))
    return rows


def main(argv):
    refs = argv or DEFAULT
    print("| study | entry | points | solved | wall [s] |")
    print("|---|---|---|---|---|")
    for ref in refs:
        for study, name, n, ok, wall in time_study(ref):
            print(f"| {study} | {name} | {n} | {ok} | {wall:.2f} |")


if __name__ == "__main__":
    main(sys.argv[1:])
