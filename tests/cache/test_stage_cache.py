"""The stage cache (nhstudy.cache.stages): a re-run of an unchanged study reuses every stage and
writes the same results; an edit re-does what it touches; damaged entries are recomputed; the
size limit evicts least recently used entries; `nhstudy cache info|clear`."""
from __future__ import annotations

import json
import os
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from nhstudy.cache import stats
from nhstudy.cache.stages import StageCache, _write_figures, digest, fingerprint
from nhstudy.cache.store import entries, evict, parse_size
from nhstudy.cli.commands import main

ROOT = Path(__file__).resolve().parents[2]
STUDY = (ROOT / "studies" / "knife_edge.yaml").read_text(encoding="utf-8").replace(
    "system: ../systems/knife_edge.yaml", f"system: {ROOT / 'systems' / 'knife_edge.yaml'}")


@pytest.fixture
def cache(tmp_path, monkeypatch):
    where = tmp_path / "cache"
    monkeypatch.setenv("NHSTUDY_CACHE", str(where))
    monkeypatch.delenv("NHSTUDY_NO_CACHE", raising=False)
    monkeypatch.setenv("NHSTUDY_REPLAY", "0")     # each stage on its own (tests/test_replay.py: the whole run)
    return where


def _run(study: Path, out: Path, fmt="json"):
    result = CliRunner().invoke(main, ["run", "--quiet", "--format", fmt, "--out", str(out), str(study)])
    assert result.exit_code == 0, result.output
    return json.loads((out / "results.json").read_text(encoding="utf-8"))


def _without_run_time(results: dict) -> dict:
    r = json.loads(json.dumps(results))
    for k in ("timings", "started", "reused", "command"):
        r["provenance"].pop(k, None)
    return r


def _study(tmp_path, text=STUDY, name="knife.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _strip_times(results: dict) -> dict:
    """Results without what a recomputation changes by itself: wall times and claim seconds."""
    r = _without_run_time(results)
    for rec in r.get("simulations", {}).values():
        rec.pop("wall_s", None)
    for c in r.get("claims", []):
        c.pop("seconds", None)
    return r


def test_an_unchanged_rerun_reuses_every_stage_and_writes_the_same_results(tmp_path, cache):
    study = _study(tmp_path)
    first = _run(study, tmp_path / "a")
    second = _run(study, tmp_path / "b")
    assert _without_run_time(first) == _without_run_time(second)
    reused = second["provenance"]["reused"]
    assert reused["simulation"] == {"reused": 2, "computed": 0}
    assert reused["solution"] == {"reused": 2, "computed": 0}
    assert reused["equilibria"]["computed"] == 0 and reused["equilibria"]["reused"] >= 2
    assert reused["claim"] == {"reused": len(second["claims"]), "computed": 0}
    assert all(v["computed"] == 0 for v in reused.values())
    assert all(v["reused"] == 0 for v in first["provenance"]["reused"].values())


def test_cached_stage_results_equal_uncached_ones(tmp_path, cache, monkeypatch):
    study = _study(tmp_path)
    _run(study, tmp_path / "a")
    cached = _run(study, tmp_path / "b")
    monkeypatch.setenv("NHSTUDY_NO_CACHE", "1")
    fresh = _run(study, tmp_path / "c")
    assert _strip_times(cached) == _strip_times(fresh)


def test_editing_one_claim_rechecks_that_claim_only(tmp_path, cache):
    study = _study(tmp_path)
    first = _run(study, tmp_path / "a")
    edited = STUDY.replace('rate: dot(phi), equals: 0}', 'rate: dot(phi), equals: dot(x)}')
    assert edited != STUDY
    second = _run(_study(tmp_path, edited), tmp_path / "b")
    reused = second["provenance"]["reused"]
    assert reused["claim"] == {"reused": len(first["claims"]) - 1, "computed": 1}
    assert reused["simulation"] == {"reused": 2, "computed": 0}
    changed = [c for c, d in zip(first["claims"], second["claims"]) if c["verdict"] != d["verdict"]]
    assert [c["name"] for c in changed] == ["(91) phi'' = 0"]       # phi'' = 0 holds, = x' does not


def test_editing_one_simulation_reintegrates_that_one_only(tmp_path, cache):
    study = _study(tmp_path)
    first = _run(study, tmp_path / "a")
    edited = STUDY.replace("initial: {x: 0, y: 0, phi: 0.3, dot(x): 2, dot(phi): 0.5}\n    t_end: 20",
                           "initial: {x: 0, y: 0, phi: 0.3, dot(x): 2, dot(phi): 0.5}\n    t_end: 10")
    assert edited != STUDY
    second = _run(_study(tmp_path, edited), tmp_path / "b")
    reused = second["provenance"]["reused"]
    assert reused["simulation"] == {"reused": 1, "computed": 1}
    assert second["simulations"]["spin_projected"]["t_end"] == 10
    assert second["simulations"]["spin"] == first["simulations"]["spin"]
    # the claims read the simulations: checked again, with the same verdicts here
    assert [c["verdict"] for c in second["claims"]] == [c["verdict"] for c in first["claims"]]


def test_a_corrupt_stage_entry_is_recomputed_and_rewritten(tmp_path, cache):
    study = _study(tmp_path)
    first = _run(study, tmp_path / "a")
    sims = [e for e in entries(cache) if e[1] == "stage_simulation"]
    assert len(sims) == 2
    for path, *_ in sims:
        doc = json.loads(path.read_text())
        doc["payload"]["value"] = {"d": {}}             # the digest no longer holds
        path.write_text(json.dumps(doc))
    before = stats["corrupt"]
    second = _run(study, tmp_path / "b")
    assert stats["corrupt"] >= before + 2
    assert second["provenance"]["reused"]["simulation"] == {"reused": 0, "computed": 2}
    assert _strip_times(first)["simulations"] == _strip_times(second)["simulations"]
    third = _run(study, tmp_path / "c")                  # rewritten: reused again
    assert third["provenance"]["reused"]["simulation"] == {"reused": 2, "computed": 0}


def test_figures_are_written_again_from_the_cache_byte_for_byte(tmp_path, cache):
    study = _study(tmp_path)
    _run(study, tmp_path / "a", "json,html")
    second = _run(study, tmp_path / "b", "json,html")
    html = (tmp_path / "b" / "report.html").read_text(encoding="utf-8")
    assert "Reused from the cache" in html and "simulation: 2 of 2" in html          # the report says so
    assert "Reused from the cache" not in (tmp_path / "a" / "report.html").read_text(encoding="utf-8")
    assert second["provenance"]["reused"]["figures_simulation"] == {"reused": 2, "computed": 0}
    a = {p.name: p.read_bytes() for p in (tmp_path / "a" / "figures").iterdir()}
    b = {p.name: p.read_bytes() for p in (tmp_path / "b" / "figures").iterdir()}
    assert a and a == b


def test_a_stored_figure_never_names_a_file_outside_the_figures_folder(tmp_path):
    for rel in ("../escape.svg", "figures/../../x.svg", "/etc/x.svg", "figures/a.py"):
        with pytest.raises(ValueError, match="not a file of the figures folder"):
            _write_figures({"records": [], "files": {rel: "<svg/>"}}, tmp_path)
    assert not (tmp_path.parent / "escape.svg").exists()


class _Study:
    class model:
        sha256 = "0" * 64
        parameter_values = {"m": 1.0}


def test_a_result_not_kept_is_not_stored_and_neither_is_what_reads_it(cache):
    calls = []

    def compute(tag):
        calls.append(tag)
        return {"value": tag}

    s = StageCache(_Study)
    assert s.get("simulation", "a", lambda: compute("a"), keep=lambda v: False) == ({"value": "a"}, False)
    s.get("claim", "c", lambda: compute("c"), depends=[("simulation", "a")])
    again = StageCache(_Study)
    again.get("simulation", "a", lambda: compute("a"), keep=lambda v: False)
    _, hit = again.get("claim", "c", lambda: compute("c"), depends=[("simulation", "a")])
    assert calls == ["a", "c", "a", "c"] and not hit
    third = StageCache(_Study)
    third.get("simulation", "b", lambda: compute("b"))
    _, hit = StageCache(_Study).get("simulation", "b", lambda: compute("b"))
    assert hit


def test_a_result_computed_with_another_backend_is_computed_again(cache, monkeypatch):
    calls = []
    monkeypatch.delenv("NHSTUDY_BACKEND", raising=False)
    StageCache(_Study).get("simulation", "s", lambda: calls.append("default") or {"v": 1})
    monkeypatch.setenv("NHSTUDY_BACKEND", "c")
    _, hit = StageCache(_Study).get("simulation", "s", lambda: calls.append("c") or {"v": 1})
    assert not hit and calls == ["default", "c"]
    _, hit = StageCache(_Study).get("simulation", "s", lambda: calls.append("c again") or {"v": 1})
    assert hit and calls == ["default", "c"]


def test_fingerprints_ignore_the_line_a_spec_was_read_from_but_not_its_content():
    from nhstudy.simulate.spec import SimulationSpec
    a = SimulationSpec(name="s", initial={"x": 1.0}, t_end=1.0, line=3)
    assert digest(a) == digest(SimulationSpec(name="s", initial={"x": 1.0}, t_end=1.0, line=40))
    assert digest(a) != digest(SimulationSpec(name="s", initial={"x": 1.0}, t_end=2.0, line=3))
    assert fingerprint(float("nan")) == "nan"


def test_the_size_limit_evicts_least_recently_used_entries_first(tmp_path):
    now = time.time()
    for i in range(5):
        p = tmp_path / f"stage_claim-{i:064x}.json"
        p.write_bytes(b"x" * 1000)
        os.utime(p, (now - 100 + i, now - 100 + i))        # entry 0 used longest ago
    (tmp_path / "notes.txt").write_text("not an entry")
    assert evict(tmp_path, limit=2500) == 3
    left = sorted(int(p.name.split("-")[1][:-5], 16) for p, *_ in entries(tmp_path))
    assert left == [3, 4] and (tmp_path / "notes.txt").exists()


def test_sizes_read_as_a_user_writes_them():
    assert parse_size("2GiB") == 2 * 1024 ** 3
    assert parse_size("500MB") == 500_000_000
    assert parse_size("1000") == 1000
    with pytest.raises(ValueError, match="expected a size such as 2GiB"):
        parse_size("lots")


def test_cache_info_and_clear(tmp_path, cache):
    _run(_study(tmp_path), tmp_path / "a")
    runner = CliRunner()
    info = runner.invoke(main, ["cache", "info"])
    assert info.exit_code == 0 and str(cache) in info.output and "stage_claim" in info.output
    n_claims = sum(1 for e in entries(cache) if e[1] == "stage_claim")
    cleared = runner.invoke(main, ["cache", "clear", "--kind", "stage_claim"])
    assert cleared.exit_code == 0 and f"removed {n_claims} entries" in cleared.output
    assert not [e for e in entries(cache) if e[1] == "stage_claim"] and entries(cache)
    bad = runner.invoke(main, ["cache", "clear", "--kind", "nonsense"])
    assert bad.exit_code == 2 and "no entries of kind 'nonsense'" in bad.output
    assert runner.invoke(main, ["cache", "clear"]).exit_code == 0 and not entries(cache)


def test_the_figures_of_a_result_not_stored_are_not_stored_either(tmp_path, cache):
    drawn = []

    def draw():
        drawn.append(1)
        (tmp_path / "figures").mkdir(exist_ok=True)
        (tmp_path / "figures" / "s_energy.svg").write_text("<svg/>")
        return [{"section": "simulations", "key": "s", "title": "t", "svg": "figures/s_energy.svg", "png": None}]

    for keep in (lambda v: False, lambda v: False, None, None):
        s = StageCache(_Study)
        s.get("simulation", "s", lambda: {"x": 1}, keep=keep)
        assert s.figures("simulation", "s", draw, tmp_path, data=s.key("simulation", "s"))[0]["svg"] \
            == "figures/s_energy.svg"
    # twice drawn while the simulation was not stored, once when it was, then from the cache
    assert len(drawn) == 3
