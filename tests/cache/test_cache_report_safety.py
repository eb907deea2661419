"""The report and the cache against hostile files (issues #20, #27): no script survives into a
report, a forged replay entry cannot supply the HTML report, a tampered results.json is exit 2
naming the key, every file a stage reads is in its key, a damaged codec value is a miss, and
NHSTUDY_CACHE_MAX is a size (enforced after every command)."""
from __future__ import annotations

import base64
import copy
import hashlib
import json
import re
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from nhstudy.cache import lookup, stats
from nhstudy.cache.codec import CodecError, decode
from nhstudy.cache.store import _canonical, entries, write_entry
from nhstudy.cli.commands import main
from nhstudy.report.example import sleigh_records
from nhstudy.report.figures import inline_svg

ROOT = Path(__file__).resolve().parents[2]

# the four payloads of issue #20 (the regex sanitizer let each through), as well-formed XML
PAYLOAD = ('<script>alert(1)</script >'
           '<g onmouseover="alert(2)"><rect width="3" height="3"/></g>'
           '<a href="javascript:alert(3)"><rect width="4" height="4"/></a>'
           '<use xlink:href="javascript:alert(3)"/>'
           '<rect width="5" height="5"><set attributeName="onmouseover" to="alert(4)"/></rect>')
# and as written in the issue: not well-formed XML at all (unquoted attribute values)
PAYLOAD_LOOSE = '<g onmouseover=alert(2)><a href=javascript:alert(3)><rect/></a></g>'


def _hostile(svg: str, payload: str = PAYLOAD) -> str:
    """A genuine figure with the payload inside its root element."""
    end = svg.rindex("</svg>")
    return svg[:end] + payload + svg[end:]


def _no_payload(text: str) -> None:
    for bad in ("alert(", "<script", "onmouseover", "javascript:", "<set", "attributeName"):
        assert bad not in text, bad


@pytest.fixture
def cache(tmp_path, monkeypatch):
    where = tmp_path / "cache"
    monkeypatch.setenv("NHSTUDY_CACHE", str(where))
    for var in ("NHSTUDY_NO_CACHE", "NHSTUDY_REPLAY", "NHSTUDY_CACHE_MAX"):
        monkeypatch.delenv(var, raising=False)
    return where


def _invoke(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def _forge(path: Path, change) -> None:
    """Rewrite the cache entry ``path`` with ``change(payload)`` applied and its digest made to fit:
    a well-formed entry for exactly these inputs, as only a forger can write."""
    entry = json.loads(path.read_text())
    change(entry["payload"])
    entry["payload_sha256"] = hashlib.sha256(_canonical(entry["payload"]).encode()).hexdigest()
    path.write_text(json.dumps(entry))


# -- a small study with figures, and a second system file a claim reads ---------------------------
SYSTEM = """\
name: osc
title: an oscillator
parameters:
  m: {value: 1.0}
  k: {value: 1.0}
coordinates: [x]
kinetic: m/2*dot(x)**2
potential: k/2*x**2
"""
STUDY = """\
title: an oscillator against another system file
system: osc.yaml
formulations: [lagrange_dalembert]
simulations:
  - name: s
    initial: {x: 1, dot(x): 0}
    t_end: 2
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
    samples: 101
claims:
  - name: the other system moves the same
    trajectory: s
    matches:
      system: other.yaml
      initial: {x: 1, dot(x): 0}
      compare: [x]
    tol: 1.0e-6
    must_hold: true
"""


@pytest.fixture
def study(tmp_path):
    (tmp_path / "osc.yaml").write_text(SYSTEM)
    (tmp_path / "other.yaml").write_text(SYSTEM)
    path = tmp_path / "study.yaml"
    path.write_text(STUDY)
    return path


def _stiffer(tmp_path):
    (tmp_path / "other.yaml").write_text(SYSTEM.replace("k: {value: 1.0}", "k: {value: 4.0}"))


# -- 1. no script in a report --------------------------------------------------------------------
def test_a_matplotlib_figure_draws_the_same_and_the_payloads_do_not_survive(tmp_path):
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    ax.plot([0, 1, 2], [0, 1, 4], "o-", label="curve")
    ax.legend()
    fig.savefig(tmp_path / "m.svg")
    plt.close(fig)
    svg = (tmp_path / "m.svg").read_text()
    out = str(inline_svg(svg, "f1-"))
    for element in ("path", "use", "g", "clipPath", "defs", "rect"):   # what it draws, element for element
        assert len(re.findall(rf"<{element}\b", out)) == len(re.findall(rf"<{element}\b", svg)) > 0, element
    hostile = str(inline_svg(_hostile(svg), "f1-"))
    _no_payload(hostile)
    assert len(re.findall(r"<path\b", hostile)) == len(re.findall(r"<path\b", svg))
    with pytest.raises(ValueError, match="not well-formed"):
        inline_svg(_hostile(svg, PAYLOAD_LOOSE), "f1-")


def test_entities_and_outside_references_are_refused_or_removed():
    laughs = ('<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;">]>'
              '<svg xmlns="http://www.w3.org/2000/svg"><text>&b;</text></svg>')
    with pytest.raises(ValueError, match="DOCTYPE"):
        inline_svg(laughs, "f1-")
    out = str(inline_svg('<svg xmlns="http://www.w3.org/2000/svg"><style>@import url(http://x/a.css); '
                         '* {fill: url(http://x/b)} g {stroke: red}</style><foreignObject><div>hi</div>'
                         '</foreignObject><image href="data:image/svg+xml;base64,PHN2Zz4="/>'
                         '<g style="fill: u\\72l(http://x)"/><animate attributeName="href"/></svg>', "f1-"))
    for bad in ("http://x", "foreignObject", "data:image/svg", "\\72", "animate", "@import"):
        assert bad not in out, bad
    assert "#f1-root g{stroke: red}" in out


def test_an_edited_figure_file_is_cleaned_by_nhstudy_report(tmp_path, cache):
    out = tmp_path / "rep"
    rec = sleigh_records(out)
    (out / "results.json").write_text(json.dumps(rec))
    figure = out / rec["figures"][0]["svg"]
    figure.write_text(_hostile(figure.read_text()))
    result = _invoke("report", out, "--format", "html")
    assert result.exit_code == 0, result.output
    html = (out / "report.html").read_text()
    _no_payload(html)
    assert len(re.findall(r"<svg\b", html)) == len(rec["figures"]) + 1     # every figure still shown


def test_a_forged_figure_entry_and_a_forged_replay_entry_put_no_script_anywhere(study, tmp_path, cache):
    first = _invoke("run", "--quiet", "--format", "json,html", "--out", tmp_path / "a", study)
    assert first.exit_code == 0, first.output
    cold = {p.name: p.read_bytes() for p in (tmp_path / "a" / "figures").glob("*.svg")}
    figures = [e[0] for e in entries(cache) if e[1].startswith("stage_figures_")]
    runs = [e[0] for e in entries(cache) if e[1] == "run"]
    assert figures and len(runs) == 1

    def poison_figures(payload):
        files = payload["value"]["d"]["files"]["d"]
        for rel in files:
            if rel.endswith(".svg"):
                files[rel] = _hostile(files[rel])
    for path in figures:
        _forge(path, poison_figures)

    def poison_run(payload):
        for rel, data in payload["files"].items():
            if rel.endswith(".svg"):
                payload["files"][rel] = base64.b64encode(_hostile(base64.b64decode(data).decode()).encode()).decode()
    _forge(runs[0], poison_run)
    for env, out in (({}, "b"), ({"NHSTUDY_REPLAY": "0"}, "c")):    # the replay, then the stage cache
        result = CliRunner().invoke(main, ["run", "--quiet", "--format", "json,html", "--out", str(tmp_path / out),
                                           str(study)], env=env)
        assert result.exit_code == 0, result.output
        _no_payload((tmp_path / out / "report.html").read_text())
        for p in (tmp_path / out / "figures").glob("*.svg"):
            _no_payload(p.read_text())
            assert p.read_text().count("<path") == cold[p.name].decode().count("<path")   # the figure itself
        assert (tmp_path / out / "report.html").read_text().count("<path") == \
            (tmp_path / "a" / "report.html").read_text().count("<path")


# -- 2. a forged replay entry cannot supply report.html -------------------------------------------
def test_a_replay_entry_with_a_report_or_a_bad_record_is_computed_again(study, tmp_path, cache):
    first = _invoke("run", "--quiet", "--format", "json,html", "--out", tmp_path / "a", study)
    assert first.exit_code == 0, first.output
    run, = [e[0] for e in entries(cache) if e[1] == "run"]
    pristine = run.read_text()
    forged_html = base64.b64encode(b"<script>alert(7)</script>").decode()

    def with_report(payload):
        payload["files"]["report.html"] = forged_html

    def with_link(payload):
        results = json.loads(base64.b64decode(payload["files"]["results.json"]))
        results["figures"][0]["png"] = "javascript:alert(8)"
        payload["files"]["results.json"] = base64.b64encode(json.dumps(results).encode()).decode()
    for n, change in enumerate((with_report, with_link)):
        run.write_text(pristine)
        _forge(run, change)
        before = stats["corrupt"]
        out = tmp_path / f"b{n}"
        result = _invoke("run", "--format", "json,html", "--out", out, study)
        assert result.exit_code == 0, result.output
        assert "replayed from the cache" not in result.output and stats["corrupt"] > before
        html = (out / "report.html").read_text()
        assert "alert(" not in html and "javascript:" not in html


# -- 3. a tampered results.json is exit 2 naming the key ------------------------------------------
@pytest.mark.parametrize("tamper, where", [
    (lambda r: r["claims"][3].__setitem__("verdict", 5), "claims[3].verdict: found 5; expected a string"),
    (lambda r: r["system"].__setitem__("parameters", {"m": 1}), "system.parameters: found a mapping; expected a list"),
    (lambda r: r.__setitem__("simulations", ["coast"]), "simulations: found a list; expected a mapping"),
    (lambda r: r["figures"][0].__setitem__("png", "javascript:alert(1)"),
     "figures[0].png: found 'javascript:alert(1)'"),
    (lambda r: r["figures"][1].__setitem__("svg", "../../etc/x.svg"), "figures[1].svg: found '../../etc/x.svg'"),
    (lambda r: r["equations"]["bracket"][0].__setitem__("file", "/etc/passwd"), "equations.bracket[0].file"),
    (lambda r: r.pop("schema"), "'schema'"),
])
def test_a_tampered_results_json_is_exit_2_naming_the_key(tmp_path, cache, tamper, where):
    out = tmp_path / "rep"
    rec = copy.deepcopy(sleigh_records(out))
    rec["schema"] = 1
    (out / "results.json").write_text(json.dumps(rec))
    assert _invoke("report", out, "--format", "html").exit_code == 0      # as written, it renders
    (out / "report.html").unlink()
    tamper(rec)
    (out / "results.json").write_text(json.dumps(rec))
    result = _invoke("report", out, "--format", "html")
    assert result.exit_code == 2, result.output
    assert "results.json" in result.output and where in result.output
    assert not (out / "report.html").exists()


# -- 4. every file a stage reads is in its key ----------------------------------------------------
def test_a_changed_matches_system_changes_the_verdict_on_a_warm_cache(study, tmp_path, cache):
    assert _invoke("run", "--quiet", "--format", "json", "--out", tmp_path / "a", study).exit_code == 0
    _stiffer(tmp_path)
    for env in ({}, {"NHSTUDY_REPLAY": "0"}, {"NHSTUDY_NO_CACHE": "1"}):   # replay, stage cache, none
        result = CliRunner().invoke(main, ["run", "--quiet", "--format", "json", "--out", str(tmp_path / "b"),
                                           str(study)], env=env)
        assert result.exit_code == 1, (env, result.output)
        claim, = json.loads((tmp_path / "b" / "results.json").read_text())["claims"]
        assert claim["verdict"] == "refuted", env
    (tmp_path / "other.yaml").write_text(SYSTEM)          # back as it was: the stored verdicts again
    result = _invoke("run", "--format", "json", "--out", tmp_path / "c", study)
    assert result.exit_code == 0 and "replayed from the cache" in result.output, result.output


# -- 5. a damaged codec value is a miss -----------------------------------------------------------
def test_an_out_of_range_number_in_an_entry_is_a_miss_and_is_rewritten(cache):
    with pytest.raises(CodecError):
        decode({"n": ["int64", 1e300]}, [])
    with pytest.raises(CodecError):
        decode({"a": ["int64", [1], [1e300]]}, [])
    calls = []

    def compute():
        calls.append(1)
        return {"n": 3}
    assert lookup("test_codec", compute, x=1) == ({"n": 3}, "stored")
    path, = [e[0] for e in entries(cache) if e[1] == "test_codec"]
    _forge(path, lambda p: p.__setitem__("value", {"n": ["int64", 1e300]}))
    before = stats["corrupt"]
    assert lookup("test_codec", compute, x=1) == ({"n": 3}, "stored")      # computed again, rewritten
    assert stats["corrupt"] == before + 1 and len(calls) == 2
    assert lookup("test_codec", compute, x=1) == ({"n": 3}, "hit")


# -- 6. NHSTUDY_CACHE_MAX ---------------------------------------------------------------------------
@pytest.mark.parametrize("value", ["garbage", "-5", "nan", "1e3", "9" * 40])
def test_a_cache_limit_that_is_not_a_size_is_exit_2(cache, monkeypatch, value):
    monkeypatch.setenv("NHSTUDY_CACHE_MAX", value)
    for args in (["cache", "info"], ["validate", ROOT / "systems" / "knife_edge.yaml"]):
        result = _invoke(*args)
        assert result.exit_code == 2, result.output
        assert "NHSTUDY_CACHE_MAX" in result.output and "2GiB" in result.output and repr(value) in result.output


def _filled(cache):
    write_entry(cache, "test_fill", {"x": 1}, {"data": "x" * 10_000})
    assert [e for e in entries(cache) if e[1] == "test_fill"]


def test_the_cache_limit_holds_after_validate_derive_and_grade(cache, monkeypatch, tmp_path):
    monkeypatch.setenv("NHSTUDY_CACHE_MAX", "1000")
    commands = [["validate", ROOT / "systems" / "knife_edge.yaml"], ["derive", "knife_edge"],
                ["grade", "--quiet", "--format", "json", "--out", tmp_path / "g", "knife_edge",
                 ROOT / "tests" / "submissions" / "knife_edge"]]
    for args in commands:
        _filled(cache)
        result = _invoke(*args)
        assert result.exit_code in (0, 1), (args, result.output)
        assert sum(e[2] for e in entries(cache)) <= 1000, args


def test_a_continuation_point_left_unsolved_passes_the_schema_and_renders(tmp_path):
    """The disc's conveyor-belt family leaves points the continuation could not solve with state,
    omega and eigenvalues null: a genuine results.json, which `nhstudy report` (and so the replay)
    must accept, while a number where the state belongs is still refused."""
    from nhstudy.report.example import sleigh_records
    from nhstudy.report.schema import results_problems

    records = sleigh_records()
    family = next(v for v in records["equilibria"].values() if len(v["points"]) > 1)
    family["points"][-1].update(state=None, omega=None, eigenvalues=None, max_real=None, stability=None)
    assert results_problems(records) == []
    out = tmp_path / "rep"
    out.mkdir()
    (out / "results.json").write_text(json.dumps(records))
    done = CliRunner().invoke(main, ["report", str(out), "--format", "html"])
    assert done.exit_code == 0, done.output
    family["points"][-1]["state"] = 5
    assert [p.path for p in results_problems(records)][0].endswith(".state")
