"""A Monte Carlo sweep's members in one batched integration against one integration each (the
serial path, ``batch: false``): the same outcomes, the trajectories within what the tolerance
allows; the study-file option, validated; the default of --workers as the documented rule."""
from dataclasses import replace

import numpy as np
import pytest
from click.testing import CliRunner

from nhstudy import derive
from nhstudy.cli.commands import main
from nhstudy.core.context import StudyContext
from nhstudy.study.load import load_study
from nhstudy.sweeps import montecarlo_shared, plan, run as run_sweeps
from nhstudy.sweeps.members import integrate_members
from nhstudy.sweeps.work import _montecarlo_state, draw_sample
from nhstudy.simulate.initial import initial_problems

STUDY = """
title: the rolling coin's wobble over a cloud of starts
system: rolling_coin
formulations: [lagrange_dalembert]
simulations:
  - name: roll
    initial: {{x: 0, y: 0, theta: 0.05, psi: 0, phi: 0, dot(phi): 3, dot(psi): 0, dot(theta): 0}}
    t_end: 3
    samples: 61
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
sweeps:
  - name: wobble
    simulation: roll
    samples: 6
    t_end: 2
    vary: {{theta: {{normal: [0.1, 0.03]}}, dot(phi): {{uniform: [0.2, 4]}}}}
    record: {{fell: "max(theta) > 0.5", final_tilt: "final(theta)"}}{batch}
report: {{formats: [json]}}
"""


@pytest.fixture(scope="module")
def wobble(tmp_path_factory):
    """(context, sweep) of the study above: the coin derived once for every test."""
    path = tmp_path_factory.mktemp("mc") / "wobble.yaml"
    path.write_text(STUDY.format(batch=""))
    study = load_study(path)
    ctx = StudyContext(study=study, model=study.model, derivation=derive(study.model, ["lagrange_dalembert"]),
                       log=lambda m: None)
    return ctx, study.sweeps[0]


def _sweep(ctx, sweep):
    ctx.study = replace(ctx.study, sweeps=(sweep,))
    return run_sweeps(ctx, workers=1)[sweep.name]


def _members(ctx, sweep, batch):
    """The sweep's samples integrated as the sweep does, batched or one by one: (SimResults, problem, spec)."""
    shared = montecarlo_shared(ctx, sweep, "test")
    sim = shared["simulation"]
    assert sim.t_end == sweep.t_end == 2.0
    problem = _montecarlo_state(shared)
    X0 = []
    for i in range(sweep.samples):
        x0, issues = initial_problems(problem, {**sim.initial, **draw_sample(sweep.vary, shared["seed"], i)},
                                      project=sim.project)
        assert not issues
        X0.append(x0)
    return integrate_members(problem, sim, X0, 60.0, batch=batch), problem, sim


def test_a_batched_sweep_has_the_outcomes_of_the_serial_one(wobble):
    ctx, sweep = wobble
    batched, serial = _sweep(ctx, sweep), _sweep(ctx, replace(sweep, batch=False))
    assert batched["summary"]["integration"].startswith("batched per chunk (DOP853; each member its own steps")
    assert serial["summary"]["integration"] == "serial, one integration per member (batch: false)"
    assert (batched["summary"]["samples_per_chunk"], serial["summary"]["samples_per_chunk"]) == (100, 10)
    # the trajectories the outcomes come from: in lockstep each member takes its own run's steps,
    # with as many evaluations (scipy's step logic per member)
    b_runs, problem, sim = _members(ctx, sweep, True)
    s_runs, _, _ = _members(ctx, sweep, False)
    assert all(r.extra.get("lockstep") for r in b_runs) and not any(r.extra.get("lockstep") for r in s_runs)
    assert [r.nsteps for r in b_runs] == [r.nsteps for r in s_runs] and len({r.nsteps for r in s_runs}) > 1
    assert [r.nfev for r in b_runs] == [r.nfev for r in s_runs]
    theta = problem.state_names.index("theta")
    fell = []
    for b, s, pb, ps in zip(b_runs, s_runs, batched["points"], serial["points"]):
        assert b.ok and s.ok and np.array_equal(b.t, s.t) and pb["status"] == ps["status"] == "ok"
        # Each accepted step keeps a run's local error per component within sqrt(2n + 1) (atol +
        # rtol |y|) (an RMS norm below 1 over the 2n + 1 components); over these 2 s of rolling
        # (no exponential growth) either run's global error is at most its steps times that, so
        # the two differ by at most the sum of both (tests/simulate/test_ensemble.py); with the
        # same steps they differ by rounding only, far less.
        bound = (b.nsteps + s.nsteps) * np.sqrt(b.X.shape[1] + 1) * (sim.atol + sim.rtol * np.max(np.abs(s.X), axis=0))
        assert np.all(np.abs(b.X - s.X) <= bound)
        # each path's outcomes are its own trajectory's
        assert pb["outcomes"]["final_tilt"] == b.X[-1, theta] and ps["outcomes"]["final_tilt"] == s.X[-1, theta]
        assert pb["outcomes"]["fell"] == ps["outcomes"]["fell"] == bool(np.max(s.X[:, theta]) > 0.5)
        assert abs(pb["outcomes"]["final_tilt"] - ps["outcomes"]["final_tilt"]) <= bound[theta]
        fell.append(ps["outcomes"]["fell"])
    assert True in fell and False in fell          # the sample has both outcomes, so the equality says something
    assert batched["statistics"]["fell"] == serial["statistics"]["fell"]


def test_batch_false_in_the_study_file_and_a_bad_value_located(tmp_path):
    good = tmp_path / "good.yaml"
    good.write_text(STUDY.format(batch="\n    batch: false"))
    assert load_study(good).sweeps[0].batch is False
    bad = tmp_path / "bad.yaml"
    bad.write_text(STUDY.format(batch="\n    batch: 'no'"))
    result = CliRunner().invoke(main, ["validate", str(bad)])
    assert result.exit_code == 2, result.output
    assert "sweeps[0].batch" in result.output and "found 'no'; expected true" in result.output


def test_the_default_of_workers_is_the_documented_rule(wobble):
    ctx, sweep = wobble
    coin_map = load_study("rolling_coin_map")
    rattleback = load_study("rattleback_reversals")
    # a small machine: serial, whatever the work
    big = replace(rattleback, sweeps=(replace(rattleback.sweeps[0], samples=2000),))
    assert plan.default_workers(big, cores=2)[0] == 1
    # the bundled sweeps on 8 cores: the coin map (1083 points) does not pay a cluster back; the
    # rattleback's 60 samples are one batched chunk
    assert plan.chunk_count(coin_map.sweeps[0]) == 10       # 19 rows of inertia, 2 a chunk
    assert plan.default_workers(coin_map, cores=8)[0] == 1
    assert plan.default_workers(rattleback, cores=8) == (1, "serial: one chunk per sweep")
    # 2000 samples of 15 s: 20 chunks, far past the switch point: one worker per core, at most 8
    assert plan.default_workers(big, cores=6)[0] == 6 and plan.default_workers(big, cores=64)[0] == 8
    # the switch point by hand: 2 chunks of samples integrated alone (batch: false, 20 samples) on
    # 2 workers pay back SWITCH_FACTOR x CLUSTER_SECONDS x 2 / (2 - 1) seconds of work, estimated
    # as samples x t_end x the cost of a sample per simulated second
    per = plan.SAMPLE_SECOND_SECONDS[False]
    t_switch = plan.SWITCH_FACTOR * plan.CLUSTER_SECONDS * 2 / (20 * per)
    for t_end, workers in ((0.9 * t_switch, 1), (1.1 * t_switch, 2)):
        study = replace(ctx.study, sweeps=(replace(sweep, samples=20, batch=False, t_end=t_end),))
        assert plan.chunk_count(study.sweeps[0], study.simulations[0]) == 2
        assert plan.default_workers(study, cores=4)[0] == workers


@pytest.mark.slow
def test_the_bundled_rattleback_sweep_batched_has_the_serial_outcomes():
    # the bundled sweep, shortened (8 samples of 6 s: reversals happen from t ~ 0.9 s on): each
    # sample's own steps in lockstep, so the same outcomes and t_first to rounding (asked here only
    # within 10 rtol = 1e-9 s, what two runs of the same steps cannot exceed without a bug)
    study = load_study("rattleback_reversals")
    sweep = replace(study.sweeps[0], samples=8, t_end=6.0)
    ctx = StudyContext(study=study, model=study.model, derivation=derive(study.model, ["lagrange_dalembert"]),
                       log=lambda m: None)
    batched, serial = _sweep(ctx, sweep), _sweep(ctx, replace(sweep, batch=False))
    for p, q in zip(batched["points"], serial["points"]):
        assert p["status"] == q["status"] == "ok"
        assert (p["outcomes"]["reversed"], p["outcomes"]["ever_reversed"]) == \
            (q["outcomes"]["reversed"], q["outcomes"]["ever_reversed"])
        if q["outcomes"]["t_first"] is not None:
            assert p["outcomes"]["t_first"] == pytest.approx(q["outcomes"]["t_first"], abs=1e-9)
    assert {p["outcomes"]["ever_reversed"] for p in serial["points"]} == {True, False}


def test_with_backend_c_each_member_steps_in_the_c_loop(wobble, monkeypatch):
    from nhstudy.numeric.native import native_unavailable
    from nhstudy.sweeps import work
    if native_unavailable():
        pytest.skip(f"the c backend is not available: {native_unavailable()}")
    ctx, sweep = wobble
    b_runs, _, sim = _members(ctx, sweep, True)                   # llvm: the lockstep
    monkeypatch.setenv("NHSTUDY_BACKEND", "c")
    work._STATE.clear()                                           # the chunks' problem, compiled for c
    try:
        native = _sweep(ctx, sweep)
        c_runs, problem, _ = _members(ctx, sweep, True)
    finally:
        work._STATE.clear()
    assert problem._native is not None
    assert native["summary"]["integration"].startswith("DOP853; each member alone in the C step loop")
    assert all(r.extra["loop"] == "native" and not r.extra.get("lockstep") for r in c_runs)
    # each member its own run's steps either way (scipy's step logic, in C or per member in lockstep)
    assert [r.nsteps for r in c_runs] == [r.nsteps for r in b_runs] and [r.nfev for r in c_runs] == [r.nfev for r in b_runs]
    for c, b in zip(c_runs, b_runs):
        assert c.ok and np.array_equal(c.t, b.t)
        np.testing.assert_allclose(c.X, b.X, rtol=0, atol=1e-9 * max(1.0, float(np.abs(b.X).max())))
    assert [p["status"] for p in native["points"]] == ["ok"] * sweep.samples
