"""`nhstudy run`: end to end, exit codes, the atomic output directory, failures, baselines."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from nhstudy.cli.commands import main

ROOT = Path(__file__).resolve().parents[2]

TINY = """\
title: tiny knife edge
system: {root}/systems/knife_edge.yaml
formulations: [lagrange_dalembert]
simulations:
  - name: spin
    initial: {{x: 0, y: 0, phi: 0, dot(x): 1, dot(phi): 1}}
    t_end: 2
    samples: 50
checks:
  energy_drift: 1.0e-9
  constraint_drift: 1.0e-9
report:
  formats: [json]
"""

FALL_SYSTEM = """\
name: fall
title: radial fall into an attracting centre
parameters: {k: 1}
coordinates: [x]
kinetic: dot(x)**2/2
potential: -k/x
"""

FALL_STUDY = """\
title: a run with one failing simulation
system: fall.yaml
simulations:
  - name: crash
    initial: {x: 1, dot(x): 0}
    t_end: 3
    samples: 300
  - name: before
    initial: {x: 1, dot(x): 0}
    t_end: 1
    samples: 50
checks:
  energy_drift: 1.0e-6
report:
  formats: [json]
"""


def run(*args):
    return CliRunner().invoke(main, ["run", *map(str, args)], catch_exceptions=False)


@pytest.fixture(scope="module")
def knife_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("reports") / "knife_edge"
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("NHSTUDY_REPLAY", "0")     # a computed run (its report timings in results.json), never a replay
        result = run("knife_edge", "--out", out, "--format", "json,html", "--quiet")
    return result, out


def test_json_alone_draws_no_figures(tmp_path):
    # figures are drawn only for a format that shows them: json alone writes none, and the same run
    # with html draws them (test_knife_edge_csv_and_figures)
    out = tmp_path / "knife"
    run("knife_edge", "--out", out, "--format", "json", "--quiet")
    r = json.loads((out / "results.json").read_text())
    assert r["figures"] == [] and not (out / "figures").exists()
    assert (out / "simulations" / "spin.csv").exists()


def test_knife_edge_end_to_end(knife_report):
    result, out = knife_report
    assert result.exit_code == 0, result.output
    r = json.loads((out / "results.json").read_text())
    for key in ("schema", "nhstudy_version", "study", "system", "parameters", "passed", "checks", "constraints",
                "formulations", "simulations", "solutions"):
        assert key in r, key
    assert r["schema"] == 1 and r["passed"] is True
    assert set(r["study"]) >= {"title", "file", "sha256"}
    assert r["system"]["name"] == "knife_edge" and r["system"]["coordinates"] == ["x", "y", "phi"]
    assert r["constraints"]["no_side_slip"]["integrable"] is False
    for c in r["checks"]:
        assert set(c) >= {"name", "passed", "measured", "limit"}
        assert c["passed"] is True
    names = {c["name"] for c in r["checks"]}
    assert {"energy_drift:spin", "constraint_drift:spin", "formulation_agreement",
            "solution_error:paper_unit_speed"} <= names
    sim = r["simulations"]["spin"]
    assert sim["status"] == "ok" and sim["method"] == "DOP853" and sim["nfev"] > 0
    assert sim["energy_drift"] < 1e-9 and sim["constraint_drift"] < 1e-8 and sim["wall_s"] > 0
    sol = r["solutions"]["paper_unit_speed"]
    assert sol["symbolic_residual"] == "0" and sol["max_error"] < 1e-7
    assert r["formulations"]["hamiltonian"]["max_disagreement"] < 1e-12


def test_knife_edge_csv_and_figures(knife_report):
    _, out = knife_report
    rows = list(csv.reader((out / "simulations" / "spin.csv").open()))
    head = rows[0]
    assert head[:7] == ["t", "x", "y", "phi", "dot(x)", "dot(y)", "dot(phi)"]
    assert {"lambda_no_side_slip", "energy", "work", "residual_no_side_slip"} <= set(head)
    assert len(rows) == 1 + 500
    # the CSV is the trajectory: phi = t at unit turning rate
    i = head.index("phi")
    assert float(rows[-1][i]) == pytest.approx(float(rows[-1][0]), rel=1e-9)
    r = json.loads((out / "results.json").read_text())
    kinds = {(f["key"], Path(f["svg"]).stem.split("_")[-1]) for f in r["figures"]}
    assert {("spin", "coordinates"), ("spin", "energy"), ("spin", "constraints"), ("spin", "multipliers")} <= kinds
    for f in r["figures"]:
        assert (out / f["svg"]).stat().st_size > 0 and (out / f["png"]).read_bytes()[:4] == b"\x89PNG"


def test_invalid_study_exits_2_and_writes_nothing(tmp_path):
    study = tmp_path / "bad.yaml"
    study.write_text(TINY.format(root=ROOT).replace("t_end: 2", "t_end: two"))
    out = tmp_path / "out"
    result = run(study, "--out", out)
    assert result.exit_code == 2
    assert "simulations[0].t_end" in result.output
    assert not out.exists()


def test_inconsistent_initial_velocities_exit_2(tmp_path):
    study = tmp_path / "bad.yaml"
    study.write_text(TINY.format(root=ROOT).replace("dot(x): 1,", "dot(x): 1, dot(y): 1,"))
    result = run(study, "--out", tmp_path / "out", "--quiet")
    assert result.exit_code == 2 and "no_side_slip" in result.output and "inconsistent" in result.output
    assert "bad.yaml:6: simulations[0].initial:" in result.output      # file, line, YAML path


def test_atomic_output_directory(tmp_path, monkeypatch):
    study = tmp_path / "tiny.yaml"
    study.write_text(TINY.format(root=ROOT))
    out = tmp_path / "reports" / "tiny"
    assert run(study, "--out", out, "--quiet", "--format", "json,html").exit_code == 0
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert Path("results.json") in before

    import nhstudy.simulate.plots

    def broken(*a, **k):
        raise RuntimeError("disk full while drawing")

    monkeypatch.setattr(nhstudy.simulate.plots, "simulation_figures", broken)
    monkeypatch.setenv("NHSTUDY_NO_CACHE", "1")       # drawn, not copied from the cache
    failed = run(study, "--out", out, "--quiet", "--format", "json,html")   # a bug: exit 3, one line, no traceback
    assert failed.exit_code == 3 and "internal error: RuntimeError: disk full while drawing" in failed.output
    assert "Traceback" not in failed.output
    after = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert after == before                                   # the old report, byte for byte
    assert sorted(p.name for p in out.parent.iterdir()) == ["tiny"]   # no staging left behind
    monkeypatch.undo()
    assert run(study, "--out", out, "--quiet").exit_code == 0  # and a good run replaces it


def test_failed_simulation_is_recorded_and_exits_1(tmp_path):
    (tmp_path / "fall.yaml").write_text(FALL_SYSTEM)
    study = tmp_path / "fall_study.yaml"
    study.write_text(FALL_STUDY)
    out = tmp_path / "out"
    result = run(study, "--out", out, "--quiet")
    assert result.exit_code == 1
    r = json.loads((out / "results.json").read_text())
    crash, before = r["simulations"]["crash"], r["simulations"]["before"]
    assert crash["status"] == "failed" and abs(crash["t_stopped"] - 1.1107207345) < 1e-6
    assert "left the domain" in crash["message"]
    assert before["status"] == "ok"                          # the run went on with the other task
    rows = list(csv.reader((out / "simulations" / "crash.csv").open()))
    assert 100 < len(rows) - 1 < 300 and float(rows[-1][0]) == pytest.approx(crash["t_stopped"])
    assert r["passed"] is False
    assert any(c["name"] == "simulation:crash" and c["passed"] is False for c in r["checks"])


def test_baseline_comparison_and_regression(tmp_path):
    study = tmp_path / "tiny.yaml"
    # a loose tolerance, so the energy drift (~1e-7) is well above the comparison's floor of 1e-12
    study.write_text(TINY.format(root=ROOT).replace("    samples: 50\n", "    samples: 50\n    rtol: 1.0e-6\n"
                                                    "    atol: 1.0e-8\n").replace("drift: 1.0e-9", "drift: 1.0e-3"))
    first = tmp_path / "a"
    assert run(study, "--out", first, "--quiet").exit_code == 0
    same = run(study, "--out", tmp_path / "b", "--baseline", first / "results.json", "--quiet")
    assert same.exit_code == 0
    r = json.loads((tmp_path / "b" / "results.json").read_text())
    assert r["comparison"]["regressed"] is False
    base = json.loads((first / "results.json").read_text())
    assert base["simulations"]["spin"]["energy_drift"] > 1e-10
    base["simulations"]["spin"]["energy_drift"] = 1e-30         # a baseline far better than now
    (tmp_path / "old.json").write_text(json.dumps(base))
    worse = run(study, "--out", tmp_path / "c", "--baseline", tmp_path / "old.json", "--quiet")
    r = json.loads((tmp_path / "c" / "results.json").read_text())
    assert r["passed"] is True                                  # every check passes ...
    assert worse.exit_code == 1 and r["comparison"]["regressed"] is True   # ... but it regressed


CLAIM = """\
claims:
  - name: "(98) the turning rate is constant"
    rate: dot(phi)
    equals: 0
"""


def test_claims_plug_into_the_pipeline_and_a_crashing_stage_keeps_the_work(tmp_path, monkeypatch):
    study = tmp_path / "tiny.yaml"
    study.write_text(TINY.format(root=ROOT) + CLAIM)
    out = tmp_path / "out"
    assert run(study, "--out", out, "--quiet").exit_code == 0
    r = json.loads((out / "results.json").read_text())
    assert [c["verdict"] for c in r["claims"]] == ["confirmed"]      # phi'' = 0 on the knife edge
    import nhstudy.claims

    def crash(ctx):
        raise ZeroDivisionError("boom")

    monkeypatch.setattr(nhstudy.claims, "run", crash)
    monkeypatch.setenv("NHSTUDY_NO_CACHE", "1")        # computed again, not replayed from the cache
    result = run(study, "--out", out, "--quiet")
    assert result.exit_code == 1
    r = json.loads((out / "results.json").read_text())
    assert r["simulations"]["spin"]["status"] == "ok"               # the simulations were kept
    assert "ZeroDivisionError: boom" in r["errors"]["claims"]
    assert any(c["name"] == "claims:run" and c["passed"] is False for c in r["checks"])


def test_default_output_directory_and_bad_format(tmp_path, monkeypatch):
    study = tmp_path / "tiny.yaml"
    study.write_text(TINY.format(root=ROOT))
    monkeypatch.chdir(tmp_path)
    assert run(study, "--format", "jsn").exit_code == 2            # usage error, nothing run
    assert not (tmp_path / "reports").exists()
    assert run(study, "--quiet").exit_code == 0
    assert (tmp_path / "reports" / "tiny" / "results.json").is_file()   # reports/<study name>/


FRAME_SYSTEM = """\
name: frame
title: a particle seen from a frame moving with speed w*t
parameters: {w: 1}
coordinates: [x]
kinetic: (dot(x) + w*t)**2/2
"""

FRAME_STUDY = """\
title: explicit time dependence, and a kinetic energy with terms linear in the velocity
system: frame.yaml
simulations:
  - name: s
    initial: {x: 1, dot(x): 0}
    t_end: 5
    samples: 100
checks:
  energy_drift: 1.0e-9
report:
  formats: [json]
"""


def test_explicit_time_dependence_closes_the_balance_of_the_energy_function(tmp_path):
    # L = T = (x' + w t)^2/2: the energy function h = x' dL/dx' - L = (x'^2 - w^2 t^2)/2 and
    # dh/dt = -dL/dt|explicit = -w (x' + w t). The motion x'' = -w (x' + w t = const = 0 from rest)
    # keeps h = 0 and does no work: the balance closes, and the check is a pass
    (tmp_path / "frame.yaml").write_text(FRAME_SYSTEM)
    study = tmp_path / "study.yaml"
    study.write_text(FRAME_STUDY)
    result = run(study, "--out", tmp_path / "out", "--quiet")
    r = json.loads((tmp_path / "out" / "results.json").read_text())
    check = next(c for c in r["checks"] if c["name"] == "energy_drift:s")
    assert check["passed"] is True and check["measured"] < 1e-12
    sim = r["simulations"]["s"]
    assert "energy function" in sim["energy_quantity"]
    assert "explicit time dependence of the Lagrangian" in sim["energy_note"]
    assert abs(sim["energy_initial"]) < 1e-15            # h(0) = (0 - 0)/2
    assert result.exit_code == 0 and r["passed"] is True

def test_report_renders_again_from_results_json_without_computing(knife_report, monkeypatch):
    _, out = knife_report
    html = out / "report.html"
    before = html.read_text()
    html.unlink()
    import sys
    import nhstudy.derive  # noqa: F401 - the module, which the package's `derive` function shadows
    monkeypatch.setattr(sys.modules["nhstudy.derive"], "derive", lambda *a, **k: pytest.fail("report must not derive"))
    result = CliRunner().invoke(main, ["report", str(out), "--format", "html"])
    assert result.exit_code == 0, result.output
    again = html.read_text()
    # the same report; results.json also holds the first run's report timing, now in the timings table
    import re
    timing = re.compile(r"<tr><td>report html</td><td class=\"n\">[^<]*</td></tr>|<tfoot>.*?</tfoot>", re.S)
    assert "report html" in again
    assert timing.sub("", again) == timing.sub("", before)


def test_report_of_a_folder_without_results_is_exit_2(tmp_path):
    result = CliRunner().invoke(main, ["report", str(tmp_path)])
    assert result.exit_code == 2 and "results.json: not found" in result.output


def test_one_figure_helper_writes_the_same_bytes_each_time(tmp_path):
    """nhstudy.simulate.plots.save_figure (every figure of a report goes through it, the equilibria's and the
    sweeps' too): no date or software stamp, so drawing the same figure twice gives the same files."""
    import time

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from nhstudy.simulate.plots import save_figure
    out = []
    for k, tight in enumerate((False, False, True, True)):
        fig, ax = plt.subplots()
        ax.plot([0, 1, 2], [0, 1, 4])
        folder = tmp_path / str(k)
        svg, png = save_figure(fig, folder, "f", dpi=110 if tight else 100, tight=tight)
        assert (svg, png) == ("figures/f.svg", "figures/f.png") and not plt.get_fignums()
        out.append(((folder / svg).read_bytes(), (folder / png).read_bytes()))
        time.sleep(1.1)                      # a date stamp, were there one, would differ
    assert out[0] == out[1] and out[2] == out[3] and out[0] != out[2]
    assert b"<dc:date>" not in out[0][0]
