"""Ensembles: initial: as a list or a grid, integrated as one batch through rhs_many (issue 11)."""
from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from nhstudy import derive, load_system
from nhstudy.core.errors import InputError
from nhstudy.numeric import compile as compile_eq
from nhstudy.simulate import integrate
from nhstudy.simulate.ensemble import batched_solver, integrate_ensemble, member_initial_states
from nhstudy.simulate.system import SimSystem
from nhstudy.study.load import MAX_ENSEMBLE_POINTS, MAX_MEMBERS, SimulationSpec, load_study
from nhstudy.cli.validate import validate_file

KNIFE = """title: knife edge ensemble
system: knife_edge
simulations:
  - name: fan
    initial: {initial}
    t_end: 1
    samples: {samples}
"""

FALL = """\
name: fall
title: A particle in an attracting centre (the equations end at x = 0)
parameters: {k: 1}
coordinates: [x]
kinetic: dot(x)**2/2
potential: -k/x
"""

PENDULUM = """\
name: pendulum
title: A plain pendulum
parameters: {g: 1}
coordinates: [th]
kinetic: dot(th)**2/2
potential: -g*cos(th)
"""


def _study(tmp_path, initial, samples=50):
    p = tmp_path / "s.yaml"
    p.write_text(KNIFE.format(initial=initial, samples=samples))
    return p


def _problems(path):
    with pytest.raises(InputError) as e:
        load_study(path)
    return e.value.problems


@pytest.fixture(scope="module")
def coin():
    return compile_eq(derive(load_system("rolling_coin"), ["lagrange_dalembert"]).primary)


def _system(tmp_path_factory, text, name):
    p = tmp_path_factory.mktemp("sys") / f"{name}.yaml"
    p.write_text(text)
    return compile_eq(derive(load_system(p), ["lagrange_dalembert"]).primary)


@pytest.fixture(scope="module")
def pendulum(tmp_path_factory):
    return _system(tmp_path_factory, PENDULUM, "pendulum")


@pytest.fixture(scope="module")
def fall(tmp_path_factory):
    return _system(tmp_path_factory, FALL, "fall")


def _ens_spec(members, **kw):
    base = dict(name="e", initial=members[0], t_end=3.0, method="DOP853", rtol=1e-10, atol=1e-12, samples=60,
                members=tuple(members), ensemble={"kind": "list"})
    base.update(kw)
    return SimulationSpec(**base)


# -- the study format ---------------------------------------------------------------------------
def test_a_single_initial_mapping_is_no_ensemble(tmp_path):
    s = load_study(_study(tmp_path, "{x: 0, y: 0, phi: 0, dot(x): 1, dot(phi): 1}"))
    spec = s.simulations[0]
    assert spec.members == () and spec.ensemble is None and not spec.is_ensemble
    assert spec.initial == {"x": 0.0, "y": 0.0, "phi": 0.0, "dot(x)": 1.0, "dot(phi)": 1.0}


def test_a_grid_is_the_product_in_the_order_written_the_last_key_fastest(tmp_path):
    s = load_study(_study(tmp_path, "{x: 0, y: 0, phi: {from: 0, to: 0.2, num: 3}, dot(x): 1, "
                                    "dot(phi): {from: 1, to: 2, num: 2}}"))
    spec = s.simulations[0]
    got = [(m["phi"], m["dot(phi)"]) for m in spec.members]
    assert got == [(0.0, 1.0), (0.0, 2.0), (0.1, 1.0), (0.1, 2.0), (0.2, 1.0), (0.2, 2.0)]
    assert all(m["x"] == 0 and m["dot(x)"] == 1 for m in spec.members)
    assert list(spec.members[0]) == ["x", "y", "phi", "dot(x)", "dot(phi)"]        # keys as written
    assert spec.ensemble == {"kind": "grid", "axes": [["phi", [0.0, 0.1, 0.2]], ["dot(phi)", [1.0, 2.0]]]}
    assert spec.initial == spec.members[0]


def test_a_grid_value_may_be_an_expression_of_parameters(tmp_path):
    s = load_study(_study(tmp_path, "{x: 0, y: 0, phi: {from: 0, to: pi/2, num: 3}, dot(x): 1, dot(phi): 1}"))
    assert [m["phi"] for m in s.simulations[0].members] == pytest.approx([0, np.pi / 4, np.pi / 2], abs=1e-15)


def test_a_list_of_initial_mappings(tmp_path):
    s = load_study(_study(tmp_path, "[{x: 0, y: 0, phi: 0, dot(x): 1, dot(phi): 1}, "
                                    "{x: 1, y: 0, phi: 0.5, dot(x): 2, dot(phi): -1}]"))
    spec = s.simulations[0]
    assert spec.ensemble == {"kind": "list"} and len(spec.members) == 2
    assert spec.members[1] == {"x": 1.0, "y": 0.0, "phi": 0.5, "dot(x)": 2.0, "dot(phi)": -1.0}


@pytest.mark.parametrize("initial, path, found, expected", [
    ("{x: 0, y: 0, phi: 0, dot(x): {from: 1, to: 2}, dot(phi): 1}", "simulations[0].initial.dot(x)",
     "required key(s) num missing", "expected a grid {from, to, num}"),
    ("{x: 0, y: 0, phi: 0, dot(x): {from: 1, to: 2, num: 2.5}, dot(phi): 1}", "simulations[0].initial.dot(x).num",
     "found 2.5", "expected a whole number from 2 to"),
    ("{x: 0, y: 0, phi: 0, dot(x): {from: 1, to: 2, num: 1}, dot(phi): 1}", "simulations[0].initial.dot(x).num",
     "found 1", "expected a whole number from 2 to"),
    ("{x: 0, y: 0, phi: 0, dot(x): {from: 1, to: 2, num: 3, step: 1}, dot(phi): 1}",
     "simulations[0].initial.dot(x).step", "unknown key 'step'", "expected one of from, to, num"),
    ("{x: 0, y: 0, phi: 0, dot(x): {from: 1, to: 1, num: 3}, dot(phi): 1}", "simulations[0].initial.dot(x)",
     "from and to are both 1", "expected a range"),
    ("{x: 0, y: 0, phi: 0, dot(x): {from: one, to: 2, num: 3}, dot(phi): 1}", "simulations[0].initial.dot(x).from",
     "undeclared name(s) one", "an initial value may use the parameters"),
    ("{x: 0, y: 0, phi: 0, dot(z): {from: 1, to: 2, num: 3}, dot(phi): 1}", "simulations[0].initial.dot(z)",
     "'dot(z)' is not a coordinate or velocity", "expected one of x, y, phi"),
    ("[{x: 0, y: 0, phi: 0, dot(x): 1, dot(phi): 1}, {x: 0, y: 0, phi: {from: 0, to: 1, num: 2}, dot(x): 1}]",
     "simulations[0].initial[1].phi", "a grid {from, to, num} inside a list", "expected a number"),
    ("[{x: 0, y: 0, phi: 0, dot(x): 1, dot(phi): 1}, 3]", "simulations[0].initial[1]", "found 3",
     "expected a mapping"),
    ("[{x: 0, y: 0, phi: 0, dot(x): 1, dot(phi): 1}, {x: 0, phi: 0, dot(x): 1}]", "simulations[0].initial[1]",
     "initial position(s) of y missing", "every coordinate needs a value"),
    ("[]", "simulations[0].initial", "found an empty list", "expected a list of initial mappings"),
    (f"{{x: 0, y: 0, phi: {{from: 0, to: 1, num: 100}}, dot(x): {{from: 1, to: 2, num: {MAX_MEMBERS // 100 + 1}}}, "
     f"dot(phi): 1}}", "simulations[0].initial", f"100 x {MAX_MEMBERS // 100 + 1} = ",
     f"expected at most {MAX_MEMBERS}"),
])
def test_bad_ensembles_get_located_errors(tmp_path, initial, path, found, expected):
    p = _study(tmp_path, initial)
    problems = _problems(p)
    hits = [q for q in problems if q.path == path]
    assert hits, [str(q) for q in problems]
    q = hits[0]
    assert q.file == str(p) and q.line is not None and q.line >= 4
    assert found in q.message
    if expected:
        assert expected in q.message


def test_plot_names_a_state_of_an_ensemble(tmp_path):
    p = _study(tmp_path, "{x: 0, y: 0, phi: 0, dot(x): 1, dot(phi): {from: 1, to: 2, num: 3}}")
    p.write_text(p.read_text() + "    plot: phi\n")
    assert load_study(p).simulations[0].plot == "phi"
    p.write_text(p.read_text().replace("plot: phi", "plot: psi"))
    q = [q for q in _problems(p) if q.path == "simulations[0].plot"][0]
    assert "found 'psi'" in q.message and "expected a coordinate or velocity" in q.message and q.line == 8
    p = _study(tmp_path, "{x: 0, y: 0, phi: 0, dot(x): 1, dot(phi): 1}")
    p.write_text(p.read_text() + "    plot: phi\n")
    q = [q for q in _problems(p) if q.path == "simulations[0].plot"][0]
    assert "one initial mapping" in q.message


def test_members_times_samples_is_capped_at_validation(tmp_path):
    samples = MAX_ENSEMBLE_POINTS // 100 + 1
    p = _study(tmp_path, "{x: 0, y: 0, phi: 0, dot(x): 1, dot(phi): {from: 1, to: 2, num: 100}}", samples=samples)
    q = [q for q in _problems(p) if q.path == "simulations[0].samples"][0]
    assert f"100 members x {samples} samples" in q.message and f"expected at most {MAX_ENSEMBLE_POINTS}" in q.message
    assert q.line == 7
    # the valid twin
    p = _study(tmp_path, "{x: 0, y: 0, phi: 0, dot(x): 1, dot(phi): {from: 1, to: 2, num: 100}}",
               samples=MAX_ENSEMBLE_POINTS // 100)
    assert len(load_study(p).simulations[0].members) == 100


def test_each_member_is_validated_as_a_single_simulation_and_located(tmp_path):
    # member 1 of the list is inconsistent (dot(y) = 1 at phi = 0 violates no side slip)
    p = _study(tmp_path, "[{x: 0, y: 0, phi: 0, dot(x): 1, dot(phi): 1}, "
                         "{x: 0, y: 0, phi: 0, dot(x): 1, dot(y): 1, dot(phi): 1}]")
    found = validate_file(p)
    assert [q.path for q in found] == ["simulations[0].initial[1]"]
    assert "inconsistent" in found[0].message and "'no_side_slip'" in found[0].message and found[0].line == 5
    # a grid member is named by its grid values; at phi = pi/2 the constraint fixes dot(x), which is given
    p = _study(tmp_path, "{x: 0, y: 0, phi: {from: 0, to: pi/2, num: 2}, dot(x): 1, dot(phi): 1}")
    found = validate_file(p)
    assert len(found) == 1 and found[0].path == "simulations[0].initial"
    assert found[0].message.startswith("member 1 of the grid (phi = 1.5708): ")
    # the valid twin
    p = _study(tmp_path, "{x: 0, y: 0, phi: {from: 0, to: 1, num: 2}, dot(x): 1, dot(phi): 1}")
    assert validate_file(p) == []


# -- the batched integration ------------------------------------------------------------------
def _coin_members(spins):
    return [{"x": 0, "y": 0, "theta": 0.1, "psi": 0, "phi": 0, "dot(phi)": float(w), "dot(psi)": 0.3,
             "dot(theta)": 0} for w in spins]


def test_the_batched_ensemble_agrees_with_serial_runs(coin):
    spec = _ens_spec(_coin_members(np.linspace(0.5, 4, 12)))
    X0, found = member_initial_states(coin, spec)
    assert not found
    ens = integrate_ensemble(coin, spec, X0)
    assert ens.mode == "batched" and ens.status == "ok"
    single = replace(spec, members=(), ensemble=None)
    for j, x0 in enumerate(X0):
        s = integrate(coin, single, x0)
        b = ens.members[j]
        assert s.ok and b.ok and np.array_equal(s.t, b.t)
        # Each accepted step keeps a run's local error within its tolerance: per component at most
        # sqrt(2n + 1) (atol + rtol |y|) (an RMS norm below 1 over 2n + 1 components). Over N steps,
        # for this short run (no exponential growth to speak of), the global error of either run is
        # at most N such terms, so the two differ by at most the sum of both.
        scale = np.sqrt(X0.shape[1] + 1) * (spec.atol + spec.rtol * np.max(np.abs(s.X), axis=0))
        bound = (s.nsteps + b.nsteps) * scale
        assert np.all(np.abs(s.X - b.X) <= bound), (j, np.max(np.abs(s.X - b.X) / bound))
        # and in fact far closer than that bound
        assert np.max(np.abs(s.X - b.X)) < 1e3 * spec.rtol * max(1.0, np.max(np.abs(s.X)))
        assert b.nsteps == ens.nsteps              # the members share the batch's steps
    # each member's drift measured at the batch's every step and sample
    assert all(r.extra["step_drift"]["steps"] == ens.nsteps for r in ens.members)


def test_each_block_of_the_batched_norm_is_the_norm_of_a_single_run():
    # the batched DOP853/RK45 error norm, member by member, against scipy's own on each block
    rng = np.random.default_rng(1)
    M, d = 5, 7
    for method in ("DOP853", "RK45", "RK23"):
        cls = batched_solver(method)
        f = lambda t, y: -y
        batch = cls(f, 0.0, np.ones(M * d), 1.0, members=M, dim=d, rtol=1e-6, atol=1e-9)
        single = getattr(__import__("scipy.integrate", fromlist=[method]), method)(f, 0.0, np.ones(d), 1.0,
                                                                                    rtol=1e-6, atol=1e-9)
        K = rng.standard_normal((batch.K.shape[0], M * d))
        scale = 1e-3 * (1 + rng.random(M * d))
        worst = batch._estimate_error_norm(K, 0.1, scale)
        each = [single._estimate_error_norm(K[:, j * d:(j + 1) * d], 0.1, scale[j * d:(j + 1) * d])
                for j in range(M)]
        np.testing.assert_allclose(batch.member_norms, each, rtol=1e-13)
        assert worst == pytest.approx(max(each), rel=1e-13)
        # scipy's plain norm over the stacked state is the RMS of them: smaller than the worst
        plain = super(cls, batch)._estimate_error_norm(K, 0.1, scale)
        assert plain < worst


def test_a_hard_member_among_easy_ones_keeps_its_own_accuracy(pendulum):
    # one large swing among 49 at rest: with the norm over the stacked state, the swing's error
    # would be averaged with 49 zeros (a tolerance ~7 times looser); with each member's own norm it
    # is as accurate as when it runs alone
    members = [{"th": 3.0, "dot(th)": 0.0}] + [{"th": 0.0, "dot(th)": 0.0}] * 49
    spec = _ens_spec(members, t_end=30.0, rtol=1e-7, atol=1e-9, samples=31)
    X0, _ = member_initial_states(pendulum, spec)
    ref = integrate(pendulum, replace(spec, members=(), ensemble=None, rtol=1e-13, atol=1e-14), X0[0])
    alone = integrate(pendulum, replace(spec, members=(), ensemble=None), X0[0])
    ens = integrate_ensemble(pendulum, spec, X0)
    err_alone = np.max(np.abs(alone.X - ref.X))
    err_batch = np.max(np.abs(ens.members[0].X - ref.X))
    assert err_batch <= 2 * err_alone
    # the twin: scipy's own norm over the stacked state is looser for the hard member
    system = SimSystem(pendulum)

    def F(t, y):
        Y = y.reshape(50, 3)
        return np.concatenate([system.F(t, row) for row in Y])
    Y0 = np.hstack((X0, np.zeros((50, 1)))).ravel()
    plain = solve_ivp(F, (0, 30.0), Y0, method="DOP853", rtol=1e-7, atol=1e-9, t_eval=ref.t)
    err_plain = np.max(np.abs(plain.y[:2].T - ref.X))
    assert err_plain > 3 * err_batch


def test_a_failing_member_is_recorded_and_the_others_go_on(fall):
    # from x = 1: at rest it falls into the centre (x -> 0, where the equations end) in ~1.1;
    # with dot(x) = 2 or 3 it escapes (the escape speed is sqrt(2) at x = 1)
    members = [{"x": 1.0, "dot(x)": 2.0}, {"x": 1.0, "dot(x)": 0.0}, {"x": 1.0, "dot(x)": 3.0}]
    spec = _ens_spec(members, t_end=3.0, samples=31)
    X0, _ = member_initial_states(fall, spec)
    ens = integrate_ensemble(fall, spec, X0)
    assert ens.status == "failed" and ens.failed == [1]
    bad = ens.members[1]
    assert bad.status == "failed" and "left the domain of the equations" in bad.message
    assert 1.0 < bad.t_stopped < 1.2 and bad.t[-1] == bad.t_stopped and len(bad.t) > 5   # what it computed
    single = replace(spec, members=(), ensemble=None)
    for j in (0, 2):
        r, s = ens.members[j], integrate(fall, single, X0[j])
        assert r.ok and r.t[-1] == 3.0 and np.array_equal(r.t, s.t)
        assert np.max(np.abs(r.X - s.X)) < 1e-7
    alone = integrate(fall, single, X0[1])
    assert alone.status == "failed" and bad.message.split(" = ")[0] == alone.message.split(" = ")[0]
    assert bad.t_stopped == pytest.approx(alone.t_stopped, rel=1e-6)


SINGULAR = """\
name: vanishing
title: An inertia x**2 that vanishes at x = 0, where the potential pushes it
parameters: {k: 1}
coordinates: [x, y]
kinetic: x**2*dot(x)**2/2 + dot(y)**2/2
potential: k*x
"""


def test_a_member_whose_mass_matrix_becomes_singular_fails_alone(tmp_path_factory):
    # from x = 1 the motion reaches x = 0 at t = 0.943 (M = x**2 singular there); from x = 3 not
    # before t = 2: the first fails in a stage of the batch, the second goes on
    p = _system(tmp_path_factory, SINGULAR, "vanishing")
    members = [{"x": 1.0, "y": 0, "dot(x)": 0.0, "dot(y)": 1}, {"x": 3.0, "y": 0, "dot(x)": 0.0, "dot(y)": 1}]
    spec = _ens_spec(members, t_end=2.0, samples=41)
    X0, _ = member_initial_states(p, spec)
    ens = integrate_ensemble(p, spec, X0)
    bad, good = ens.members
    alone = integrate(p, replace(spec, members=(), ensemble=None), X0[0])
    assert alone.status == "failed" and "mass matrix is singular" in alone.message
    assert bad.status == "failed" and "mass matrix is singular" in bad.message and "in the step from" in bad.message
    assert bad.t_stopped == pytest.approx(alone.t_stopped, rel=1e-9) and bad.t[-1] == bad.t_stopped
    s = integrate(p, replace(spec, members=(), ensemble=None), X0[1])
    assert good.ok and s.ok and np.max(np.abs(good.X - s.X)) < 1e-8


def test_a_member_not_finite_at_the_start_fails_alone(coin):
    # NaN in one member's state: that member fails at the start, the others run
    spec = _ens_spec(_coin_members([1.0, 2.0]), t_end=0.5)
    X0, _ = member_initial_states(coin, spec)
    X0 = np.vstack((X0[:1], np.full((1, X0.shape[1]), np.nan), X0[1:]))
    spec = replace(spec, members=spec.members[:1] + spec.members[:1] + spec.members[1:])
    ens = integrate_ensemble(coin, spec, X0)
    assert ens.failed == [1] and "not finite" in ens.members[1].message
    assert ens.members[0].ok and ens.members[2].ok


def test_rhs_many_marks_a_singular_row(coin):
    X = np.random.default_rng(3).standard_normal((4, 2 * coin.n))
    X[2] = np.nan
    out = coin.rhs_many(0.0, X, singular="nan")
    assert np.all(np.isnan(out[2])) and np.all(np.isfinite(np.delete(out, 2, axis=0)))
    np.testing.assert_allclose(np.delete(out, 2, axis=0), [coin.rhs(0.0, x) for x in np.delete(X, 2, axis=0)],
                               rtol=1e-13, atol=1e-15)
    from nhstudy.numeric import SingularSystemError
    with pytest.raises(SingularSystemError):
        coin.rhs_many(0.0, X)


def test_implicit_methods_run_member_by_member(pendulum):
    spec = _ens_spec([{"th": 1.0, "dot(th)": 0.0}, {"th": 2.0, "dot(th)": 0.0}], method="Radau", rtol=1e-8,
                     atol=1e-10, t_end=2.0)
    X0, _ = member_initial_states(pendulum, spec)
    ens = integrate_ensemble(pendulum, spec, X0)
    assert ens.mode == "serial" and "Radau" in ens.note and ens.status == "ok"
    s = integrate(pendulum, replace(spec, members=(), ensemble=None), X0[1])
    np.testing.assert_array_equal(ens.members[1].X, s.X)


# -- the run: results.json, CSV, report ---------------------------------------------------------
FALL_STUDY = """title: falling and escaping
system: fall.yaml
simulations:
  - name: one
    initial: {x: 1, dot(x): 2}
    t_end: 6
    samples: 31
  - name: cloud
    initial: {x: 1, dot(x): {from: 0, to: 3, num: 4}}
    t_end: 6
    samples: 31
checks: {energy_drift: 1.0e-6}
"""


def test_the_run_records_an_ensemble_and_its_failing_member(tmp_path):
    from nhstudy.pipeline.run import run_study
    (tmp_path / "fall.yaml").write_text(FALL)
    p = tmp_path / "s.yaml"
    p.write_text(FALL_STUDY)
    out = run_study(p, out_dir=tmp_path / "out", formats=("html", "json"), quiet=True)
    assert out.exit_code == 1                                  # a member failed
    r = json.loads((tmp_path / "out" / "results.json").read_text())
    one, cloud = r["simulations"]["one"], r["simulations"]["cloud"]
    assert set(one) - {"t_stopped"} <= set(cloud)              # every key a single simulation has
    assert one["drift_measured_at"].startswith("every accepted step (")
    e = cloud["ensemble"]
    assert e["members"] == 4 and e["kind"] == "grid" and e["integration"] == "batched"
    assert e["axes"] == {"dot(x)": [0.0, 1.0, 2.0, 3.0]}
    # dot(x) = 0 and 1 fall into the centre (1 after going out to x = 2, at t = 5.71); 2 and 3 escape
    assert e["failed_members"] == [0, 1] and cloud["status"] == "failed"
    assert "2 of 4 members failed" in cloud["message"] and "dot(x) = 0" in cloud["message"]
    assert [m["status"] for m in e["member"]] == ["failed", "failed", "ok", "ok"]
    assert e["worst_member"] == 0 and cloud["t_stopped"] == e["member"][0]["t_stop"] < 6
    assert e["final_spread_over"] == 2 and e["final_spread"]["x"]["max"] > e["final_spread"]["x"]["min"]
    assert e["member"][3]["given"] == {"x": 1.0, "dot(x)": 3.0}
    drifts = [m["energy_drift"] for m in e["member"]]
    assert cloud["energy_drift"] == max(drifts)
    names = {c["name"]: c for c in r["checks"]}
    assert names["simulation:cloud"]["passed"] is False and "member 0" in names["simulation:cloud"]["detail"]
    assert names["energy_drift:cloud"]["status"] == "not_applicable"
    # the CSV: one file, a member column, the members one after the other
    rows = (tmp_path / "out" / "simulations" / "cloud.csv").read_text().splitlines()
    assert rows[0].startswith("member,t,x,dot(x)")
    assert [int(row.split(",")[0]) for row in rows[1:]] == sorted(int(row.split(",")[0]) for row in rows[1:])
    assert sum(1 for row in rows[1:] if row.startswith("3,")) == 31
    html = (tmp_path / "out" / "report.html").read_text()
    assert "An ensemble of 4 initial states" in html and "2 of 4 members failed" in html
    assert any(f["key"] == "cloud" and "ensemble_energy" in f["svg"] for f in r["figures"])


def test_an_ensemble_cannot_be_swept_or_claimed_as_one_motion(tmp_path):
    p = _study(tmp_path, "{x: 0, y: 0, phi: 0, dot(x): 1, dot(phi): {from: 1, to: 2, num: 3}}")
    text = p.read_text() + ("claims:\n  - {name: turns, trajectory: fan, reverses: dot(phi)}\n"
                            "sweeps:\n  - {name: mc, simulation: fan, samples: 3, vary: {dot(x): {uniform: [0, 1]}},"
                            " record: {r: \"final(x)\"}}\n")
    p.write_text(text)
    problems = _problems(p)
    msgs = {q.path: q.message for q in problems}
    assert "is an ensemble" in msgs["sweeps[0].simulation"]
    assert any("is an ensemble" in m and "trajectory" in m for m in msgs.values())


def test_an_unchanged_ensemble_is_reused_from_the_stage_cache(tmp_path, monkeypatch):
    from click.testing import CliRunner

    from nhstudy.cli.commands import main
    monkeypatch.setenv("NHSTUDY_CACHE", str(tmp_path / "cache"))
    monkeypatch.delenv("NHSTUDY_NO_CACHE", raising=False)
    monkeypatch.setenv("NHSTUDY_REPLAY", "0")      # the stage cache itself (tests/test_replay.py: the whole run)
    (tmp_path / "fall.yaml").write_text(FALL)
    p = tmp_path / "s.yaml"
    p.write_text(FALL_STUDY)
    outs = []
    for k in range(2):
        res = CliRunner().invoke(main, ["run", "--format", "html,json", "--out", str(tmp_path / f"o{k}"), str(p)])
        assert res.exit_code == 1, res.output
        outs.append((res.output, json.loads((tmp_path / f"o{k}" / "results.json").read_text())))
    assert "cloud: an ensemble of 4 initial states (DOP853, t_end = 6): reused from the cache" in outs[1][0]
    first, second = (o[1]["simulations"]["cloud"] for o in outs)
    assert first == second                     # the stored wall time included: nothing recomputed
    assert (tmp_path / "o0" / "simulations" / "cloud.csv").read_text() == \
        (tmp_path / "o1" / "simulations" / "cloud.csv").read_text()
    assert {f["svg"] for f in outs[0][1]["figures"]} == {f["svg"] for f in outs[1][1]["figures"]}
    assert all((tmp_path / "o1" / f["svg"]).is_file() for f in outs[1][1]["figures"])
