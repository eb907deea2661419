"""Sweeps: the outcome language, Wilson intervals, equilibrium grids and Monte Carlo ensembles run
serially and on a dask LocalCluster with the same results bit for bit, an interrupted sweep that
resumes, a worker killed mid-sweep, a point past its time limit, Routh's general criterion along the
inertia axis, and located input errors."""
import json
import math
import os
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from nhstudy.cli.commands import main
from nhstudy.input.expr import ExprError
from nhstudy.sweeps import engine, wilson_interval
from nhstudy.sweeps.records import parse_record
from nhstudy.sweeps.work import draw_sample

HERE = Path(__file__).resolve().parent.parent


# -- the outcome language ----------------------------------------------------------------------------
def test_outcomes_of_a_trajectory_by_hand():
    t = np.linspace(0, 2, 201)
    x = np.cos(np.pi * t)                  # changes sign first at t = 1/2
    series = {"x": x, "dot(x)": -np.pi * np.sin(np.pi * t)}

    def values_of(e):
        return series[str(e)]
    assert parse_record("final(x) * initial(x) < 0").evaluate(t, values_of) is False   # cos(2 pi) = 1
    assert parse_record("first_zero(x)").evaluate(t, values_of) == pytest.approx(0.5, abs=1e-4)
    assert parse_record("max(dot(x)) - min(dot(x))").evaluate(t, values_of) == pytest.approx(2 * np.pi, rel=1e-3)
    assert parse_record("mean(x) >= -0.01").boolean


@pytest.mark.parametrize("text, why", [("x > 0", "inside one of"), ("final(x) < 1 < 2", "one comparison"),
                                       ("__import__('os')", "not allowed"), ("final(x, y)", "takes one"),
                                       ("final(dot(1))", "in final(dot(1))"), ("final(x) and 1", "not allowed")])
def test_a_bad_outcome_is_refused(text, why):
    with pytest.raises(ExprError) as exc:
        parse_record(text)
    assert why in str(exc.value)


def test_wilson_interval_is_the_textbook_one():
    # R: prop.test(5, 20, correct = FALSE)$conf.int = 0.1118617 0.4687009
    lo, hi = wilson_interval(5, 20)
    assert lo == pytest.approx(0.1118617, abs=1e-6) and hi == pytest.approx(0.4687009, abs=1e-6)
    assert wilson_interval(0, 10)[0] == 0.0


def test_samples_do_not_depend_on_how_the_work_is_split():
    vary = (("dot(phi)", "uniform", (1.0, 4.0)), ("theta", "normal", (0.05, 0.02)))
    alone = [draw_sample(vary, 7, i) for i in range(10)]
    assert alone[3] == draw_sample(vary, 7, 3)
    assert all(1.0 <= s["dot(phi)"] <= 4.0 for s in alone) and len({s["theta"] for s in alone}) == 10


# -- a small coin map -----------------------------------------------------------------------------------
STUDY = """
title: a small map of the rolling coin
system: rolling_coin
formulations: [lagrange_dalembert]
simulations:
  - name: roll
    initial: {{x: 0, y: 0, theta: 0.05, psi: 0, phi: 0, dot(phi): 3, dot(psi): 0, dot(theta): 0}}
    t_end: 2
    samples: 101
equilibria:
  - name: upright
    symmetries: [x_translation, y_translation, heading, spin]
    pin: {{x: 0, y: 0, psi: 0, phi: 0, dot(psi): 0}}
    family: {{name: spin_rate, expr: dot(phi), values: {{from: 0.5, to: 3.5, num: 7}}, start: 3.5}}
    guess: {{theta: 0, dot(phi): 3.5, dot(x): 3.5}}
    omega: {{spin: 3.5, x_translation: 3.5}}
sweeps:
  - name: coin_map
    equilibrium: upright
    grid:
      spin_rate: {{from: 0.5, to: 3.5, num: 7}}
      I_a: {{from: 0.3, to: 0.9, num: {rows}}}
    time_limit: {limit}
  - name: wobble
    simulation: roll
    samples: 8
    vary: {{theta: {{normal: [0.05, 0.02]}}, dot(phi): {{uniform: [1, 4]}}}}
    record: {{fell: "max(theta) > 0.5", final_tilt: "final(theta)"}}
claims:
  - name: "Routh's criterion along the inertia axis"
    source: "Routh, Advanced Dynamics, art. 244: Omega^2 = m g R I_d / (I_a (I_a + m R^2))"
    value: dot(phi)
    at: coin_map
    change: to_stable
    equals: sqrt(m*g*R*I_d/(I_a*(I_a + m*R**2)))
    tol: 1.0e-6
report: {{formats: [json]}}
"""


def _run(tmp_path, name, *args, rows=4, limit=120):
    path = tmp_path / f"{name}.yaml"
    path.write_text(STUDY.format(rows=rows, limit=limit))
    out = tmp_path / f"out_{name}"
    result = CliRunner().invoke(main, ["run", str(path), "--out", str(out), "--quiet", *args])
    return result, json.loads((out / "results.json").read_text())


def test_serial_and_a_two_worker_cluster_give_the_same_sweeps_bit_for_bit(tmp_path):
    r1, serial = _run(tmp_path, "serial", "--workers", "1")
    r2, cluster = _run(tmp_path, "cluster", "--workers", "2")
    assert r1.exit_code == 0 and r2.exit_code == 0, r1.output + r2.output
    assert serial["sweeps"]["coin_map"]["summary"]["engine"] == "serial"
    assert cluster["sweeps"]["coin_map"]["summary"]["engine"] == "dask"
    for name in ("coin_map", "wobble"):
        a, b = serial["sweeps"][name], cluster["sweeps"][name]
        for rec in (a, b):
            rec.pop("summary")
        assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)
    # the map's boundary is Routh's criterion at every inertia of the grid
    claim = serial["claims"][0]
    assert claim["verdict"] == "confirmed" and claim["samples"] == 4 and claim["measured"] < 1e-8
    pts = serial["sweeps"]["coin_map"]["points"]
    assert {tuple(p["values"]) for p in pts} == {("spin_rate", "I_a")} and len(pts) == 28
    assert (tmp_path / "out_serial" / "sweeps" / "coin_map.csv").read_text().count("\n") == 29


def test_an_interrupted_sweep_computes_only_what_is_missing(tmp_path):
    calls = []

    def work(chunk, shared):
        calls.append(chunk["i"])
        return {"i": chunk["i"], "square": chunk["i"] ** 2}
    chunks = [{"i": i} for i in range(6)]
    with pytest.raises(KeyboardInterrupt):
        engine.run_chunks(work, chunks, {}, key="k", checkpoint=tmp_path / "ck", stop_after=2)
    assert calls == [0, 1]
    calls.clear()
    results, rec = engine.run_chunks(work, chunks, {}, key="k", checkpoint=tmp_path / "ck")
    assert calls == [2, 3, 4, 5] and rec["reused"] == 2
    whole, _ = engine.run_chunks(work, chunks, {}, key="k", checkpoint=None)
    assert results == whole
    # another key (an edited sweep) reuses nothing
    calls.clear()
    engine.run_chunks(work, chunks, {}, key="other", checkpoint=tmp_path / "ck")
    assert calls == list(range(6))


def test_a_worker_killed_mid_sweep_is_recovered(tmp_path, monkeypatch):
    pytest.importorskip("dask.distributed")
    # spawned workers start with this process's sys.path: they can import the helper
    monkeypatch.syspath_prepend(str(HERE / "helpers"))
    from chaos_work import dying_equilibrium_chunk
    from nhstudy import derive, load_system
    from nhstudy.equilibria.spec import validate_equilibria
    from nhstudy.core.errors import Document, Problems
    from nhstudy.sweeps.work import equilibrium_chunk
    entry = {"name": "upright", "symmetries": ["x_translation", "y_translation", "heading", "spin"],
             "pin": {"x": 0, "y": 0, "psi": 0, "phi": 0, "dot(psi)": 0},
             "family": {"name": "spin_rate", "expr": "dot(phi)", "values": {"from": 0.5, "to": 3.5, "num": 5},
                        "start": 3.5},
             "guess": {"theta": 0, "dot(phi)": 3.5, "dot(x)": 3.5}, "omega": {"spin": 3.5, "x_translation": 3.5}}
    model = load_system("rolling_coin")
    spec = validate_equilibria([entry], Problems(Document("t", [entry], {})), model=model)[0]
    shared = {"key": "chaos", "model": model, "equations": derive(model, ["lagrange_dalembert"]).primary,
              "spec": spec, "parameters": model.parameter_values, "runtime": ("I_a",), "family_axis": "spin_rate",
              "family_values": [0.5, 1.25, 2.0, 2.75, 3.5], "time_limit": 60, "chaos_marker": str(tmp_path / "m")}
    chunks = [{"index": i, "rows": [{"I_a": v}]} for i, v in enumerate((0.4, 0.6, 0.8))]
    killed, rec = engine.run_chunks(dying_equilibrium_chunk, chunks, shared, key="chaos", workers=2)
    assert (tmp_path / "m").exists() and rec["engine"] == "dask"
    calm, _ = engine.run_chunks(equilibrium_chunk, chunks, shared, key="chaos", workers=1)
    assert json.dumps(killed, sort_keys=True) == json.dumps(calm, sort_keys=True)


def test_a_point_past_its_time_limit_is_recorded_and_the_sweep_finishes(tmp_path):
    result, r = _run(tmp_path, "timeout", "--workers", "1", rows=2, limit="1.0e-9")
    sweep = r["sweeps"]["coin_map"]
    assert sweep["summary"]["failed"] == sweep["summary"]["points"] == 14
    assert all(p["status"] == "failed" and p["reason"] == "timeout" for p in sweep["points"])
    assert any("timeout" in e["error"] for e in sweep["errors"])
    # the claim has nothing to compare with: undetermined, never confirmed
    assert r["claims"][0]["verdict"] == "undetermined"


@pytest.mark.parametrize("change, message", [
    ("equilibrium: upright", "'uprite' is not an equilibria entry"),
    ("I_a: {from: 0.3", "'I_b' is neither the family of 'upright' nor a parameter"),
    ('fell: "max(theta) > 0.5"', "sweeps[1].record.fell"),
])
def test_a_bad_sweep_is_a_located_error(tmp_path, change, message):
    text = STUDY.format(rows=3, limit=120)
    bad = {"equilibrium: upright": "equilibrium: uprite", "I_a: {from: 0.3": "I_b: {from: 0.3",
           'fell: "max(theta) > 0.5"': 'fell: "theta > 0.5"'}[change]
    path = tmp_path / "bad.yaml"
    path.write_text(text.replace(change, bad))
    result = CliRunner().invoke(main, ["validate", str(path)])
    assert result.exit_code == 2 and message in result.output, result.output
