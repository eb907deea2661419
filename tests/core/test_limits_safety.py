"""Limits (issues #20, #27): blow-ups of a fixed-step method, claims on failed simulations, LSODA with
projection, bounded time limits, the memory of an ensemble, and signals at start-up."""
from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from fuzz_support import CORPUS, invoke

POLE_TIME = math.pi / (2 * math.sqrt(2))      # x'' = -1/x^2 from x = 1 at rest reaches x = 0 at pi/(2 sqrt 2)


def _study(tmp_path, body, system=None):
    sys_file = tmp_path / "pole.yaml"
    sys_file.write_text((CORPUS / "systems" / "pole.yaml").read_text() if system is None else system)
    f = tmp_path / "study.yaml"
    f.write_text(f"title: t\nsystem: pole.yaml\nformulations: [lagrange_dalembert]\n{body}report: {{formats: [json]}}\n")
    return f


def _run(tmp_path, study, *extra):
    out = tmp_path / "out"
    r = invoke("run", "--quiet", "--format", "json", "--out", out, *extra, study)
    assert "Traceback" not in r.output and "internal error" not in r.output, r.output
    return r, json.loads((out / "results.json").read_text())


SIM = "simulations:\n  - name: s\n    initial: {x: 1, dot(x): 0}\n    t_end: 5\n    samples: 200\n"


def test_nhrattle_fails_at_the_pole_as_dop853_does(tmp_path):
    f = _study(tmp_path, SIM + "    method: nhrattle\n    step: 0.001\n  - name: d\n    initial: {x: 1, dot(x): 0}\n"
                              "    t_end: 5\n    samples: 200\n    method: DOP853\n")
    r, res = _run(tmp_path, f)
    assert r.exit_code == 1
    rattle, dop = res["simulations"]["s"], res["simulations"]["d"]
    assert rattle["status"] == dop["status"] == "failed"
    assert abs(dop["t_stopped"] - POLE_TIME) < 1e-5                          # the adaptive method: at the pole
    assert POLE_TIME - 0.01 < rattle["t_stopped"] <= POLE_TIME + 0.001       # the fixed step: at most one step past
    assert "energy error" in rattle["message"] or "pole" in rattle["message"]
    assert rattle["samples"] > 10                                            # the trajectory so far is kept


def test_a_fixed_step_across_a_denominator_zero_is_a_pole(tmp_path):
    """A step that jumps over x = 0 (large step, the energy check cannot see it first) is named as a pole."""
    from nhstudy.cache import cached_compile, cached_derive
    from nhstudy.input.model import load_system
    from nhstudy.simulate.system import SimSystem
    model = load_system(CORPUS / "systems" / "pole.yaml")
    problem = cached_compile(cached_derive(model, ["lagrange_dalembert"]).primary, model.parameter_values)
    s = SimSystem(problem)
    assert s.domain_violation(0.0, [0.01, -3.0], step=True) is None
    why = s.domain_violation(0.1, [-0.02, -3.0], step=True)
    assert "stepped through a pole" in why and "denominator x" in why
    assert SimSystem(problem).domain_violation(0.1, [-0.02, -3.0]) is None   # one state alone: no pole


@pytest.mark.parametrize("claim", ["final: x, equals: 0, tol: 10", "reverses: dot(x), equals: false",
                                   "first_zero: x - 0.5, equals: 1.0, tol: 1"])
def test_a_claim_on_a_failed_simulation_is_undetermined(tmp_path, claim):
    f = _study(tmp_path, SIM + "    method: DOP853\nclaims:\n"
                              f"  - {{name: c, trajectory: s, {claim}, must_hold: true}}\n")
    r, res = _run(tmp_path, f)
    c = res["claims"][0]
    assert c["verdict"] == "undetermined"
    assert "failed at t = 1.11072 of 5" in c["detail"]
    assert r.exit_code == 1 and "must_hold claim is undetermined" in r.output


def test_lsoda_with_projection_on_the_knife_edge_finishes(tmp_path):
    f = tmp_path / "k.yaml"
    knife = Path(__file__).resolve().parents[2] / "systems" / "knife_edge.yaml"
    f.write_text(f"title: k\nsystem: {knife}\nformulations: [lagrange_dalembert]\nsimulations:\n  - name: s\n"
                 "    initial: {x: 0, y: 0, phi: 0.3, dot(x): 2, dot(phi): 0.5}\n    t_end: 20\n    method: LSODA\n"
                 "    rtol: 1.0e-10\n    atol: 1.0e-12\n    stabilize: projection\n    samples: 500\n"
                 "report: {formats: [json]}\n")
    started = time.perf_counter()
    r, res = _run(tmp_path, f, "--time-limit", "15")
    s = res["simulations"]["s"]
    assert s["status"] == "ok", s["message"]            # was: stopped at t = 0.016 after 15 s
    assert s["nsteps"] < 20000 and time.perf_counter() - started < 14
    assert s["constraint_drift"] < 1e-8


def test_time_limits_are_bounded(tmp_path):
    r = invoke("validate", "--time-limit", "1e308", CORPUS / "systems" / "pole.yaml")
    assert r.exit_code == 2 and "86400" in r.output
    f = CORPUS / "sweep_time_limit_1e308.yaml"
    r = invoke("validate", f)
    assert r.exit_code == 2 and "sweeps[0].time_limit: found 1e+308" in r.output and "at most 86400" in r.output


def test_time_limit_caps_each_sweep_point(monkeypatch):
    from nhstudy.core.limits import capped_seconds, set_stage_seconds, stage_seconds
    before = stage_seconds()
    try:
        set_stage_seconds(10)
        assert capped_seconds(120.0) == 10.0 and capped_seconds(3.0) == 3.0
    finally:
        set_stage_seconds(before)


def test_an_ensemble_past_its_memory_limit_is_refused_with_the_bytes(tmp_path):
    study = tmp_path / "e.yaml"
    trailer = Path(__file__).resolve().parents[2] / "systems" / "n_trailer.yaml"
    from nhstudy.input.model import load_system
    from nhstudy.study.load import ENSEMBLE_BYTES_PER_VALUE, MAX_ENSEMBLE_BYTES, ensemble_values_per_point
    per = ensemble_values_per_point(load_system(trailer))
    assert per == 41                     # member, t, 10 q, 10 u, 8 lambda, E, W, error, 8 residuals
    want = 1000 * 1000 * 41 * ENSEMBLE_BYTES_PER_VALUE
    assert want > MAX_ENSEMBLE_BYTES > 200 * 1000 * 41 * ENSEMBLE_BYTES_PER_VALUE
    study.write_text(f"title: e\nsystem: {trailer}\nsimulations:\n  - name: s\n    initial: {{theta0: {{from: 0, to: 1, "
                     "num: 1000}}\n    t_end: 1\n    samples: 1000\n")
    r = invoke("validate", study)
    assert r.exit_code == 2, r.output
    assert f"e.yaml:" in r.output and "simulations[0].samples" in r.output
    assert f"an estimated {want} bytes of memory" in r.output and f"at most {MAX_ENSEMBLE_BYTES}" in r.output


# -- signals at start-up ------------------------------------------------------------------------------
EXE = Path(sys.executable).with_name("nhstudy")


def _python_floor() -> float:
    """How long this interpreter takes to start (site and the environment's .pth files) and reach the
    first line of nhstudy.cli.commands (nhstudy/__init__ and boundary): a signal before that is Python's own,
    outside what nhstudy can handle. The slowest of three starts, on a shared machine."""
    out = []
    for _ in range(3):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-c", "import nhstudy.core.boundary"], check=True)
        out.append(time.perf_counter() - t)
    return max(out)


def _interrupt(sig, delay, tmp_path):
    study = Path(__file__).resolve().parents[2] / "studies" / "rolling_coin_map.yaml"
    env = {**os.environ, "NHSTUDY_CACHE": str(tmp_path / "cache")}
    p = subprocess.Popen([str(EXE), "validate", str(study)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    time.sleep(delay)
    p.send_signal(sig)
    _, err = p.communicate(timeout=60)
    return p.returncode, err.decode(errors="replace")


def _check_signals(tmp_path, delays):
    floor = _python_floor()
    for sig, status in ((signal.SIGTERM, 143), (signal.SIGINT, 130)):
        for d in delays:
            rc, err = _interrupt(sig, floor + d, tmp_path)
            assert "Traceback" not in err and "not installed" not in err, (sig, d, err)
            assert rc in (status, 0), (sig, d, rc, err)         # 0: it had finished before the signal came
            if d <= 0.5:
                assert rc == status, (sig, d, rc, err)


@pytest.mark.skipif(not EXE.exists(), reason="the nhstudy console script is not installed")
def test_a_signal_at_start_up_is_130_or_143_without_a_traceback(tmp_path):
    _check_signals(tmp_path, (0.02, 0.1, 0.5))


@pytest.mark.slow
@pytest.mark.skipif(not EXE.exists(), reason="the nhstudy console script is not installed")
def test_a_signal_at_any_moment_of_start_up(tmp_path):
    _check_signals(tmp_path, (0.03, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.3, 1.6, 2.0))


def test_an_interrupted_import_is_never_a_missing_section(monkeypatch):
    """The import of a section that SIGTERM interrupted raises ImportError in some extension modules:
    it is re-raised as the signal, not reported as 'not installed'."""
    import importlib

    from nhstudy.core import boundary
    from nhstudy.study import load as study
    monkeypatch.setattr(boundary, "_received", [signal.SIGTERM])

    def interrupted(name):
        raise ImportError("initialization failed")
    monkeypatch.setattr(importlib, "import_module", interrupted)
    with pytest.raises(boundary.Terminated):
        study.section_module("equilibria")
    assert boundary.interrupted_status(boundary.Terminated()) == 143


# -- the whole run, each sweep point and each ensemble stage under the time limits ---------------------
STIFF = CORPUS / "systems" / "stiff.yaml"
STIFF_SIM = ("simulations:\n  - name: s\n    initial: {x: 1, dot(x): 0}\n    t_end: 100\n    method: RK45\n")


def _stiff_study(tmp_path, body):
    f = tmp_path / "stiff_study.yaml"
    f.write_text(f"title: t\nsystem: {STIFF}\nformulations: [lagrange_dalembert]\n{STIFF_SIM}{body}"
                 "report: {formats: [json]}\n")
    assert invoke("validate", f).exit_code == 0        # derived and compiled: the run's clock is the stages'
    return f


def test_time_limit_caps_each_sweep_point_in_a_run(tmp_path):
    f = _stiff_study(tmp_path, "sweeps:\n  - name: mc\n    simulation: s\n    samples: 2\n"
                               "    vary: {x: {uniform: [1, 2]}}\n    record: {xf: \"final(x)\"}\n")
    started = time.perf_counter()
    r, res = _run(tmp_path, f, "--workers", "1", "--time-limit", "2")
    points = res["sweeps"]["mc"]["points"]
    assert [p["status"] for p in points] == ["failed", "failed"]
    assert all("after 2 s of wall time" in p["reason"] for p in points)     # not the sweep's own 120 s
    assert time.perf_counter() - started < 60


def test_the_total_time_limit_is_a_limit_reached_and_the_rest_is_not_run(tmp_path):
    f = _stiff_study(tmp_path, "claims:\n  - {name: c, trajectory: s, final: x, equals: 0, tol: 10}\n")
    started = time.perf_counter()
    r, res = _run(tmp_path, f, "--time-limit", "20", "--total-time-limit", "4")
    assert r.exit_code == 2, r.output                                   # a limit reached, not a verdict
    assert "claims" not in res
    assert res["limit_reached"]["seconds"] == 4.0
    assert "total time limit (4 s" in res["limit_reached"]["not_run"]["claims"]
    assert res["simulations"]["s"]["status"] == "failed"               # cut at what was left of the 4 s
    assert time.perf_counter() - started < 15


def test_total_time_limit_is_bounded():
    r = invoke("run", "--total-time-limit", "1e308", "x.yaml")
    assert r.exit_code == 2 and "--total-time-limit" in r.output


def test_an_ensemble_stage_is_held_to_the_time_limit_with_its_drift_and_csv(tmp_path, monkeypatch):
    """Drift and CSV work after the integration count against --time-limit: members not measured in
    time are failed with the reason (the stage took 87 s under --time-limit 15 before)."""
    import nhstudy.checks.drift as checks
    slow = checks.energy_drift

    def energy_drift(problem, res):
        time.sleep(0.4)
        return slow(problem, res)
    monkeypatch.setattr(checks, "energy_drift", energy_drift)
    f = _study(tmp_path, "simulations:\n  - name: e\n    initial: {x: {from: 1, to: 2, num: 20}, dot(x): 0}\n"
                         "    t_end: 0.5\n    samples: 20\n    method: DOP853\n")
    assert invoke("validate", f).exit_code == 0
    started = time.perf_counter()
    r, res = _run(tmp_path, f, "--time-limit", "2")
    took = time.perf_counter() - started
    members = res["simulations"]["e"]["ensemble"]["member"]
    late = [m for m in members if "while measuring its drift" in m["message"]]
    assert 0 < len(late) < 20 and all(m["status"] == "failed" for m in late)
    assert r.exit_code == 1 and took < 2 + 0.4 + 6           # 20 x 0.4 s = 8 s of drift without the limit
