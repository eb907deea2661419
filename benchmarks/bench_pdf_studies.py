"""The PDF stage against the computation of the same run, per bundled study (issue 26's targets).

    python benchmarks/bench_pdf_studies.py [STUDY ...]     (default: a representative set; --all: every
                                                            bundled study; writes PDF_STUDIES.md)
    python benchmarks/bench_pdf_studies.py --all --cold    (the cold run alone, each study once; prints
                                                            its table, writes nothing)

For each study, each run a fresh process (``nhstudy run STUDY --format json,html,pdf``), in one
session and one cache of its own:

0. the peer of 1: the same cold run with ``NHSTUDY_PREDRAW=0``, the PDF's formulas drawn only when
   it is typeset (not meanwhile, by nhstudy.report.predraw), in a cache of its own;
1. cold: nothing cached. The PDF's seconds (``provenance.timings.report_pdf``) against the
   computation's, every other stage of the same run (startup, load, derive, compile, equations,
   figures, simulate, solutions, formulations, symmetries, equilibria, sweeps, claims; not the
   HTML): target ≤ 0.5×;
2. cached: the same command again, every stage from the stage cache (``NHSTUDY_REPLAY=0``: no
   whole-run replay, which would not typeset anything), the PDF reused from the cache
   (``provenance.reused.report_pdf``; the run fails the benchmark if it was not): target ≤ 3 s;
3. typeset from the cache: the same, with the stored PDF removed first, so WeasyPrint typesets it
   again from cached formulas (what a changed report costs; no target).

Times are the run's own stage timings (wall seconds), so the ratio is within one run; the machine
is shared (2 cores), so read the ratios, not the seconds.
"""
from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_pdf import drop_stored_pdfs

ROOT = Path(__file__).resolve().parent.parent
DEFAULT = ("pseudo_rigid_disc", "whipple_bicycle", "knife_edge", "rattleback")
REPORT_STAGES = ("report_html", "report_pdf")
COLD_TARGET, CACHED_TARGET_S = 0.5, 3.0


def run(study: str, out: Path, cache: Path, **env) -> dict:
    e = dict(os.environ, PYTHONPATH=str(ROOT), NHSTUDY_CACHE=str(cache), **env)
    e.pop("NHSTUDY_NO_CACHE", None)
    cmd = [sys.executable, "-m", "nhstudy.cli.commands", "run", study, "--out", str(out), "--format", "json,html,pdf", "--quiet"]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, env=e, capture_output=True, text=True, cwd=str(ROOT))
    wall = time.perf_counter() - t0
    if r.returncode not in (0, 1):          # 1: a check or claim failed, the reports are still written
        sys.exit(f"{study}: exit {r.returncode}\n{r.stderr[-3000:]}")
    results = json.loads((out / "results.json").read_text())
    prov = results["provenance"]
    timings = prov["timings"]
    return {"wall": wall, "pdf": timings.get("report_pdf"),
            "computation": sum(v for k, v in timings.items() if k not in REPORT_STAGES),
            "pdf_reused": prov.get("reused", {}).get("report_pdf", {}).get("reused") == 1,
            "pdf_bytes": (out / "report.pdf").stat().st_size}


def bench(study: str, work: Path) -> dict:
    cache = work / f"cache-{study}"
    out = work / study          # the same command each time: the PDF shows it (and so its key has it)
    # the peer first: the same cold run with the formulas drawn only when the PDF is typeset
    alone = run(study, out, work / f"cache-{study}-alone", NHSTUDY_PREDRAW="0")
    cold = run(study, out, cache)
    cached = run(study, out, cache, NHSTUDY_REPLAY="0")
    if not cached["pdf_reused"]:
        sys.exit(f"{study}: the cached run did not reuse the PDF (provenance.reused.report_pdf)")
    drop_stored_pdfs(cache)
    typeset = run(study, out, cache, NHSTUDY_REPLAY="0")
    return {"cold": cold, "cached": cached, "typeset": typeset, "alone": alone}


def table(rows: dict) -> str:
    lines = ["| study | cold: computation [s] | cold: PDF [s] | PDF / computation | ≤ 0.5× | cold run [s] | "
             "without predrawing: PDF / computation | run [s] | "
             "cached run: PDF [s] (reused) | ≤ 3 s | cached stages, PDF typeset again [s] | PDF size [MB] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for study, r in rows.items():
        cold, cached, typeset, alone = r["cold"], r["cached"], r["typeset"], r["alone"]
        ratio = cold["pdf"] / cold["computation"]
        lines.append(f"| {study} | {cold['computation']:.2f} | {cold['pdf']:.2f} | {ratio:.2f} | "
                     f"{'met' if ratio <= COLD_TARGET else 'not met'} | {cold['wall']:.1f} | "
                     f"{alone['pdf'] / alone['computation']:.2f} ({alone['pdf']:.2f} / {alone['computation']:.2f}) | "
                     f"{alone['wall']:.1f} | {cached['pdf']:.2f} | "
                     f"{'met' if cached['pdf'] <= CACHED_TARGET_S else 'not met'} | {typeset['pdf']:.2f} | "
                     f"{cold['pdf_bytes'] / 1e6:.2f} |")
    return "\n".join(lines)


def cold_table(studies, work: Path) -> None:
    """One cold run of each study: its computation, its PDF and their ratio (target ≤ 0.5×)."""
    print("| study | cold: computation [s] | cold: PDF [s] | PDF / computation | ≤ 0.5× |\n|---|---|---|---|---|")
    for study in studies:
        r = run(study, work / study, work / f"cache-{study}")
        ratio = r["pdf"] / r["computation"]
        print(f"| {study} | {r['computation']:.2f} | {r['pdf']:.2f} | {ratio:.2f} | "
              f"{'met' if ratio <= COLD_TARGET else 'not met'} |", flush=True)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("-")]
    if "--all" in sys.argv:
        studies = sorted(p.stem for p in (ROOT / "studies").glob("*.yaml"))
    else:
        studies = args or list(DEFAULT)
    work = Path(tempfile.mkdtemp(prefix="nhstudy-pdf-studies-"))
    if "--cold" in sys.argv:
        cold_table(studies, work)
        return
    rows = {}
    for study in studies:
        rows[study] = bench(study, work)
        print(study, json.dumps(rows[study]), flush=True)
    text = "\n".join([
        "# The PDF stage against the computation, per study", "",
        "`python benchmarks/bench_pdf_studies.py " + " ".join(sys.argv[1:]) + "`: each run a fresh process with "
        "`--format json,html,pdf`, one cache per study. Cold: nothing cached, the PDF's seconds against every "
        "other stage of the same run except the HTML (target ≤ 0.5×). Cached run: every stage from the stage "
        "cache (`NHSTUDY_REPLAY=0`) and the PDF reused (`provenance.reused.report_pdf`, checked; target ≤ 3 s). "
        "Last column but one: the same with the stored PDF removed, WeasyPrint typesetting it again from cached "
        "formulas (no target). The peer of the cold run, just before it: the same cold run with `NHSTUDY_PREDRAW=0` "
        "(the formulas drawn only when the PDF is typeset, not while the run computes); \"run\" is each whole "
        "command's wall time.", "",
        table(rows), "",
        f"({platform.machine()}, {os.cpu_count()} cores shared with other work, Python {platform.python_version()}; "
        "the stage timings are wall seconds of each run.)"]) + "\n"
    print(text)
    (ROOT / "benchmarks" / "PDF_STUDIES.md").write_text(text)


if __name__ == "__main__":
    main()
