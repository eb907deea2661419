"""The C step loop of RK45, RK23 and DOP853 (nhstudy.simulate.native_loop) against the Python loop
stepping scipy's solver on the same C right-hand side (the second formulation: the same method, its
own code), the energy balance E - E(0) = W of a damped system, and Kepler's collision time; the
vectorised checks of a chunk against the same checks step by step."""
import math

import numpy as np
import pytest

from nhstudy import compile, derive, load_system
from nhstudy.numeric.native import native_unavailable
from nhstudy.simulate import integrate
from nhstudy.simulate import native_loop
from nhstudy.simulate.charts import ChartWatch
from nhstudy.simulate.spec import SimulationSpec
from nhstudy.simulate.stepdrift import StepDrift
from nhstudy.simulate.system import SimSystem

pytestmark = pytest.mark.skipif(native_unavailable() is not None,
                                reason=f"the c backend is not available: {native_unavailable()}")

# the knife edge on an incline, braked by a viscous force: W = -c * integral of |v|^2 is not zero
DAMPED = """\
name: damped_knife
parameters: {m: 1.0, J: 0.4, g: 9.81, alpha: 0.3, c: 0.2}
coordinates: [x, y, phi]
kinetic: m/2*(dot(x)**2 + dot(y)**2) + J/2*dot(phi)**2
potential: -m*g*sin(alpha)*x
constraints:
  nonholonomic:
    - name: no_side_slip
      expr: dot(x)*sin(phi) - dot(y)*cos(phi)
forces: {x: -c*dot(x), y: -c*dot(y)}
"""
FALL = "name: fall\nparameters: {k: 1}\ncoordinates: [x]\nkinetic: dot(x)**2/2\npotential: -k/x\n"
ROOT_FORCE = "name: root_force\ncoordinates: [x]\nkinetic: dot(x)**2/2\nforces: {x: sqrt(1 - x)}\n"
SINGULAR = "name: sing\ncoordinates: [x]\nkinetic: x**2*dot(x)**2/2\n"
SPINNER = """\
name: spinner
coordinates: [a, b, c]
frames:
  body: {parent: N, sequence: ZXY, angles: [a, b, c]}
bodies:
  body: {frame: body, mass_center: O, mass: 1, inertia: {principal: [1, 2, 3]}}
"""
X0 = np.array([0.0, 0.0, 0.3, 1.0, math.tan(0.3), 1.0])       # on the constraint: dot(y) = tan(phi) dot(x)


def _problem(tmp_path, text, backend="c", **kw):
    name = text.split("\n", 1)[0].split(": ")[1]
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return compile(derive(load_system(path), ["lagrange_dalembert"]).primary, backend=backend, **kw)


@pytest.fixture(scope="module")
def damped(tmp_path_factory):
    return _problem(tmp_path_factory.mktemp("native"), DAMPED, runtime=("c",))


def spec(**kw):
    base = dict(name="s", initial={}, t_end=2.0, method="DOP853", rtol=1e-10, atol=1e-12, samples=101)
    base.update(kw)
    return SimulationSpec(**base)


def both(monkeypatch, problem, sp, x0, **kw):
    """(the native loop's result, the Python loop's) of one run."""
    native = integrate(problem, sp, x0, **kw)
    monkeypatch.setattr(native_loop, "ENABLED", False)
    python = integrate(problem, sp, x0, **kw)
    monkeypatch.setattr(native_loop, "ENABLED", True)
    assert native.extra["loop"] == "native" and python.extra["loop"] == "python"
    return native, python


def _same_samples(a, b, rtol=1e-12):
    assert len(a.t) == len(b.t)
    np.testing.assert_array_equal(a.t[:-1], b.t[:-1])
    scale = max(1.0, float(np.abs(b.X).max()))
    np.testing.assert_allclose(a.X, b.X, rtol=0, atol=rtol * scale)
    np.testing.assert_allclose(a.W, b.W, rtol=0, atol=rtol * max(1.0, float(np.abs(b.W).max())))


@pytest.mark.parametrize("method, rtol", [("RK45", 1e-10), ("RK23", 1e-8), ("DOP853", 1e-10)])
def test_the_native_loop_takes_scipys_steps(monkeypatch, damped, method, rtol):
    a, b = both(monkeypatch, damped, spec(method=method, rtol=rtol), X0)
    assert a.status == b.status == "ok"
    assert a.nsteps == b.nsteps and a.nfev == b.nfev, (a.nsteps, b.nsteps, a.nfev, b.nfev)
    _same_samples(a, b)
    assert a.W[-1] < -0.05                                   # the brake did work
    sa, sb = a.extra["step_drift"], b.extra["step_drift"]
    assert sa["steps"] == sb["steps"] == a.nsteps
    for key in ("energy", "velocity"):                       # figures at roundoff: equal to roundoff
        assert abs(sa[key] - sb[key]) < 1e-12, (key, sa, sb)
    E = damped.energy_many(a.t, a.X)
    assert np.abs(E - E[0] - a.W).max() < 1e3 * rtol          # the energy balance with W


def test_runtime_parameters_reach_the_c_loop(monkeypatch, damped):
    other = damped.with_parameters({"c": 0.0})               # no brake: W stays 0
    a, b = both(monkeypatch, other, spec(), X0)
    assert a.nsteps == b.nsteps
    _same_samples(a, b)
    assert np.all(a.W == 0.0)
    braked = integrate(damped, spec(), X0)
    assert braked.W[-1] < -0.05 and np.abs(braked.X[-1] - a.X[-1]).max() > 1e-3


def test_the_step_limit_inside_a_chunk(monkeypatch, damped):
    a, b = both(monkeypatch, damped, spec(method="RK45"), X0, max_steps=37)
    assert a.status == b.status == "failed" and a.message == b.message and "after 37 steps" in a.message
    # the step sizes agree to ~1e-9: at rtol 1e-10 DOP853's and RK45's error estimates are differences
    # that cancel to ~1e-7 of their terms, and scipy (BLAS) adds the stages in another order
    assert a.t_stopped == pytest.approx(b.t_stopped, rel=1e-8) and a.nsteps == b.nsteps == 37
    assert a.nfev == b.nfev
    _same_samples(a, b, rtol=1e-9)
    assert a.t[-1] == a.t_stopped < 2.0                     # the trajectory so far, ending where it stopped


def test_leaving_the_domain_inside_a_chunk(monkeypatch, tmp_path):
    p = _problem(tmp_path, FALL)
    a, b = both(monkeypatch, p, spec(t_end=3.0, samples=301), np.array([1.0, 0.0]))
    t_star = math.pi / (2 * math.sqrt(2))                     # Kepler's radial fall from rest at x = 1
    assert a.status == b.status == "failed" and a.message == b.message and "left the domain" in a.message
    assert abs(a.t_stopped - t_star) < 1e-6 and a.t_stopped == pytest.approx(b.t_stopped, rel=1e-13)
    assert a.nsteps == b.nsteps and a.nfev == b.nfev
    assert a.nsteps not in (16, 48, 112, 240)                 # not at the end of a chunk (16, 32, 64, ...)
    assert len(a.t) == len(b.t)
    np.testing.assert_allclose(a.X[:-1], b.X[:-1], rtol=1e-9)    # the samples; the last state is at the pole


@pytest.mark.parametrize("method", ["DOP853", "RK45"])
def test_a_nan_ends_the_run_with_the_trajectory_so_far(monkeypatch, tmp_path, method):
    # x'' = sqrt(1 - x): past x = 1 the force is NaN; the C loop hands those steps to scipy, whose
    # steps shrink at the edge until they are below its minimum (its message, at the same time)
    p = _problem(tmp_path, ROOT_FORCE)
    a, b = both(monkeypatch, p, spec(method=method, t_end=3.0), np.array([0.0, 0.5]))
    assert a.status == b.status == "failed" and a.message == b.message
    assert "Required step size" in a.message and a.extra["python_steps"] > 0
    assert a.t_stopped == pytest.approx(b.t_stopped, rel=1e-12)
    _same_samples(a, b)
    assert a.t[-1] == a.t_stopped and np.isfinite(a.X).all() and a.X[-1, 0] <= 1.0


def test_a_singular_mass_matrix_is_scipys_failure(monkeypatch, tmp_path):
    # T = x^2 dot(x)^2 / 2 from x = 1, dot(x) = -1: x^2 = 1 - 2t, the inertia vanishes at t = 1/2
    p = _problem(tmp_path, SINGULAR)
    a, b = both(monkeypatch, p, spec(t_end=2.0), np.array([1.0, -1.0]))
    assert a.status == b.status == "failed" and a.message == b.message
    assert "mass matrix is (nearly) singular" in a.message and abs(a.t_stopped - 0.5) < 1e-6
    inside = a.t < 0.49
    np.testing.assert_allclose(a.X[inside, 0], np.sqrt(1 - 2 * a.t[inside]), rtol=1e-8)


def test_what_the_native_loop_does_not_take_steps_in_python(damped, tmp_path):
    x0 = X0
    for sp in (spec(method="Radau"), spec(stabilize="projection"), spec(method="nhrattle", step=0.01)):
        assert integrate(damped, sp, x0).extra["loop"] == "python"
    llvm = _problem(tmp_path, DAMPED, backend="llvm")
    assert integrate(llvm, spec(), x0).extra["loop"] == "python"
    driven = _problem(tmp_path, FALL.replace("potential: -k/x", "potential: -k/x*(1 + t/10)"))
    r = integrate(driven, spec(t_end=0.5), np.array([1.0, 0.0]))   # dW/dt has -dL/dt: not the core's power
    assert r.extra["loop"] == "python" and r.status == "ok"


@pytest.fixture(scope="module")
def spinner_eq(tmp_path_factory):
    path = tmp_path_factory.mktemp("spinner") / "spinner.yaml"
    path.write_text(SPINNER)
    return derive(load_system(path), ["lagrange_dalembert"]).primary


@pytest.fixture(scope="module")
def spinner(spinner_eq):
    return compile(spinner_eq)


def test_gimbal_lock_stops_the_c_loop_where_it_stops_the_python_loop(monkeypatch, spinner_eq):
    # nearly a steady rotation about the body's x axis: b = 1.5 + t reaches pi/2 (cos b = 0, the
    # ZXY chart's singularity) near t = 0.0708, where the outer rates grow as 1/cos(b)
    p = compile(spinner_eq, backend="c")
    a, b = both(monkeypatch, p, spec(t_end=3.0, samples=200), np.array([0.0, 1.5, 0.0, 0.001, 1.0, 0.002]))
    assert a.status == b.status == "failed" and a.extra["stopped_by"] == b.extra["stopped_by"] == "coordinate_singularity"
    assert a.message.split(" = ")[0] == b.message.split(" = ")[0] and "|cos(b)|" in a.message
    assert a.nsteps == b.nsteps and a.nfev == b.nfev
    # next to the singularity the motion amplifies rounding: the stops agree to ~1e-5
    assert a.t_stopped == pytest.approx(b.t_stopped, rel=1e-4)
    assert abs(a.t_stopped - (np.pi / 2 - 1.5)) < 1e-3
    assert a.extra["coordinate_singularity"]["closest"] < 1e-4
    assert len(a.t) == len(b.t)
    np.testing.assert_allclose(a.X[:-1], b.X[:-1], rtol=1e-9, atol=1e-12)


def test_chunk_checks_equal_the_checks_step_by_step(spinner, tmp_path):
    # rows approaching gimbal lock (cos b -> 0), one of them NaN: update_steps against update
    rng = np.random.default_rng(5)
    b = np.concatenate((np.linspace(1.2, np.pi / 2 - 2e-5, 8), [np.pi / 2 - 3e-5]))
    X = np.column_stack((rng.uniform(-1, 1, 9), b, rng.uniform(-1, 1, (9, 4))))
    X[3, 1] = np.nan
    T = np.linspace(0.1, 0.9, 9)
    one, many = ChartWatch(spinner), ChartWatch(spinner)
    expected = next(((i, m) for i in range(9) if (m := one.update(T[i], X[i]))), None)
    assert many.update_steps(T, X) == expected and expected[0] == 7
    assert many.closest == one.closest
    # the domain: x of the fall stays away from 0 and changes sign between two steps
    fall = _problem(tmp_path, FALL, backend=None)
    xs = np.array([[0.9, 0.0], [0.5, -1.0], [0.2, -2.0], [-0.1, -3.0], [-0.2, -3.0]])
    T = np.arange(5.0)
    one, many = SimSystem(fall), SimSystem(fall)
    expected = next(((i, m) for i in range(5) if (m := one.domain_violation(T[i], xs[i], step=True))), None)
    assert many.domain_violation_steps(T, xs) == expected and "stepped through a pole" in expected[1]
    assert many._domain_last[0] == one._domain_last[0] == 3.0
    # the drift over rows, as step by step
    Y = np.column_stack((rng.uniform(-1, 1, (6, 6)), rng.uniform(-0.1, 0.1, 6)))
    d1, d2 = StepDrift(spinner, 0.0, Y[:1, :-1]), StepDrift(spinner, 0.0, Y[:1, :-1])
    for t, y in zip(np.arange(6.0), Y):
        d1.update(t, y[None, :])
    d2.update_steps(np.arange(6.0), Y)
    assert d1.record() == d2.record()


def test_a_check_that_raises_hands_the_run_to_the_python_loop(monkeypatch, damped):
    def boom(self, T, Y):
        raise RuntimeError("a check that cannot be evaluated")
    monkeypatch.setattr(StepDrift, "update_steps", boom)
    a = integrate(damped, spec(method="RK45"), X0)
    monkeypatch.setattr(native_loop, "ENABLED", False)
    b = integrate(damped, spec(method="RK45"), X0)
    assert a.status == b.status == "ok" and a.extra["python_steps"] == a.nsteps == b.nsteps
    assert a.nfev == b.nfev and np.array_equal(a.X, b.X) and a.extra["step_drift"] == b.extra["step_drift"]


def test_without_scipys_tables_the_rhs_is_c_and_the_loop_python(monkeypatch, tmp_path):
    from nhstudy.numeric import rk_loop

    def changed():
        raise RuntimeError("scipy's DOP853 tables are not of the shape the C step loop was written for")
    monkeypatch.setattr(rk_loop, "_tableaus", changed)
    p = _problem(tmp_path, FALL)
    assert p._native is not None and p._native.steps is None
    r = integrate(p, spec(t_end=1.0), np.array([1.0, 0.0]))
    assert r.status == "ok" and r.extra["loop"] == "python"
    # u^2/2 - 1/x = -1 from rest at x = 1: t(x) = sqrt(x (1 - x)) + arccos(sqrt(x)) over sqrt(2)
    x = r.X[-1, 0]
    assert (math.sqrt(x * (1 - x)) + math.acos(math.sqrt(x))) / math.sqrt(2) == pytest.approx(1.0, rel=1e-8)
