"""An unchanged run replayed from the cache (nhstudy.pipeline.replay): the same output folder, with
this run's provenance; any change to what the run reads computes again; a damaged entry is
recomputed; runs that depend on the machine are not stored."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from nhstudy.cache import cache_dir, stats
from nhstudy.pipeline.replay import KIND, run_inputs
from nhstudy.cache.store import entries
from nhstudy.cli.commands import main

ROOT = Path(__file__).resolve().parents[2]
# a small study: one short simulation, one claim, the knife edge's symmetries
STUDY = f"""\
title: a small knife edge
system: {ROOT / 'systems' / 'knife_edge.yaml'}
formulations: [lagrange_dalembert]
simulations:
  - name: spin
    initial: {{x: 0, y: 0, phi: 0, dot(x): 1, dot(phi): 1}}
    t_end: 20
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
    samples: 50
checks:
  energy_drift: 1.0e-8
claims:
  - name: "(98) the turning rate is constant"
    rate: dot(phi)
    equals: 0
"""


@pytest.fixture
def cache(tmp_path, monkeypatch):
    where = tmp_path / "cache"
    monkeypatch.setenv("NHSTUDY_CACHE", str(where))
    monkeypatch.delenv("NHSTUDY_NO_CACHE", raising=False)
    monkeypatch.delenv("NHSTUDY_REPLAY", raising=False)
    return where


def _run(study: Path, out: Path, fmt="json"):
    result = CliRunner().invoke(main, ["run", "--format", fmt, "--out", str(out), str(study)])
    assert result.exit_code == 0, result.output
    return json.loads((out / "results.json").read_text(encoding="utf-8")), result.output


def _files(out: Path) -> dict:
    return {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(out.rglob("*"))
            if p.is_file() and p.name != "results.json"}


def _runs(where):
    return [e for e in entries(where) if e[0].name.startswith(f"{KIND}-")]


def test_an_unchanged_run_is_replayed_with_its_own_provenance(cache, tmp_path):
    study = tmp_path / "knife.yaml"
    study.write_text(STUDY, encoding="utf-8")
    first, _ = _run(study, tmp_path / "a", "json,html")
    assert len(_runs(cache)) == 1
    again, output = _run(study, tmp_path / "b", "json,html")
    assert "replayed from the cache" in output
    prov, before = again.pop("provenance"), first.pop("provenance")
    assert again == first                                   # everything but the provenance
    assert prov["reused"] == {"run": {"reused": 1, "computed": 0}} and set(prov["timings"]) == {"replay"}
    assert prov["replayed"]["started"] == before["started"] and prov["replayed"]["timings"] == before["timings"]
    assert _files(tmp_path / "b") == _files(tmp_path / "a")   # the report, figures and CSV byte for byte
    assert (tmp_path / "b" / "report.html").is_file()


def test_a_change_to_what_the_run_reads_computes_again(cache, tmp_path):
    study = tmp_path / "knife.yaml"
    study.write_text(STUDY, encoding="utf-8")
    key = run_inputs(str(study), ["json"])
    study.write_text(STUDY + "\n# a comment changes the bytes\n", encoding="utf-8")
    assert run_inputs(str(study), ["json"]) != key
    assert run_inputs(str(study), ["json", "html"]) != run_inputs(str(study), ["json"])
    _run(study, tmp_path / "a")
    study.write_text(STUDY.replace("t_end: 20", "t_end: 19", 1), encoding="utf-8")
    results, output = _run(study, tmp_path / "b")
    assert "replayed from the cache" not in output and "run" not in results["provenance"]["reused"]


def test_a_damaged_entry_is_computed_and_stored_again(cache, tmp_path):
    study = tmp_path / "knife.yaml"
    study.write_text(STUDY, encoding="utf-8")
    first, _ = _run(study, tmp_path / "a")
    (path, *_), = _runs(cache)
    path.write_text(path.read_text().replace("results.json", "../../escape", 1))   # digest no longer holds
    corrupt = stats["corrupt"]
    again, output = _run(study, tmp_path / "b")
    assert "replayed" not in output and stats["corrupt"] > corrupt
    assert again["claims"] == first["claims"]
    assert not (tmp_path / "escape").exists()
    _, output = _run(study, tmp_path / "c")
    assert "replayed from the cache" in output


def test_no_replay_without_the_cache_or_with_a_time_limited_stage(cache, tmp_path, monkeypatch):
    study = tmp_path / "knife.yaml"
    study.write_text(STUDY, encoding="utf-8")
    monkeypatch.setenv("NHSTUDY_REPLAY", "0")
    _run(study, tmp_path / "a")
    assert run_inputs(str(study)) is None and not _runs(cache)
    monkeypatch.delenv("NHSTUDY_REPLAY")
    # a simulation stopped by its wall-time limit depends on the machine: the run is not stored
    import nhstudy.core.limits
    monkeypatch.setattr(nhstudy.core.limits, "stage_seconds", lambda: 1e-9)   # read by the driver at each run
    study.write_text(STUDY.replace("t_end: 20", "t_end: 19", 1), encoding="utf-8")   # integrated again
    result = CliRunner().invoke(main, ["run", "--quiet", "--format", "json", "--out", str(tmp_path / "b"), str(study)])
    assert result.exit_code == 1, result.output
    assert "wall" in json.loads((tmp_path / "b" / "results.json").read_text())["simulations"]["spin"]["message"]
    assert not _runs(cache)


def test_the_command_line_replays_without_importing_sympy(cache, tmp_path):
    study = tmp_path / "knife.yaml"
    study.write_text(STUDY, encoding="utf-8")
    _run(study, tmp_path / "a")
    code = ("import sys; from nhstudy.cli.commands import main\n"
            "try:\n    main(['run', '--quiet', '--format', 'json', '--out', sys.argv[1], sys.argv[2]])\n"
            "except SystemExit as e:\n    print('exit', e.code, 'sympy' in sys.modules, 'numpy' in sys.modules)\n")
    done = subprocess.run([sys.executable, "-c", code, str(tmp_path / "b"), str(study)], capture_output=True,
                          text=True, timeout=120, env={**__import__("os").environ, "NHSTUDY_CACHE": str(cache)})
    assert done.stdout.split() == ["exit", "0", "False", "False"], done.stderr
    assert json.loads((tmp_path / "b" / "results.json").read_text())["provenance"]["reused"] == \
        {"run": {"reused": 1, "computed": 0}}
