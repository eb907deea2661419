"""Initial states, stabilization, failures and the nhrattle integrator, against closed forms and theory."""
from __future__ import annotations

import pathlib
import math

import numpy as np
import pytest

from nhstudy import derive, load_system
from nhstudy.checks.drift import constraint_drift, energy_drift
from nhstudy.core.errors import InputError
from nhstudy.numeric import compile as compile_eq
from nhstudy.simulate import SOLVERS, initial_problems, initial_state, integrate, project_state
from nhstudy.simulate.spec import SimulationSpec

FALL = """\
name: fall
title: A particle falling into an attracting centre (the equations end at x = 0)
parameters: {k: 1}
coordinates: [x]
kinetic: dot(x)**2/2
potential: -k/x
"""


@pytest.fixture(scope="module")
def knife():
    return compile_eq(derive(load_system("knife_edge"), ["lagrange_dalembert"]).primary)


@pytest.fixture(scope="module")
def inclined_knife():
    return compile_eq(derive(load_system("knife_edge", {"alpha": 0.3}), ["lagrange_dalembert"]).primary)


@pytest.fixture(scope="module")
def pendulum(tmp_path_factory):
    p = pathlib.Path(__file__).parent.parent / "systems" / "cartesian_pendulum.yaml"
    return compile_eq(derive(load_system(p), ["lagrange_dalembert"]).primary)


def spec(**kw):
    base = dict(name="s", initial={}, t_end=1.0, method="DOP853", rtol=1e-10, atol=1e-12, samples=200)
    base.update(kw)
    return SimulationSpec(**base)


# -- initial velocities ------------------------------------------------------------------------
def test_missing_velocity_is_solved_from_the_constraint(knife):
    # no side slip: dot(x) sin(phi) = dot(y) cos(phi)  =>  dot(y) = tan(phi) dot(x)
    x0 = initial_state(knife, {"x": 0, "y": 0, "phi": 0.3, "dot(x)": 2.0, "dot(phi)": 1.0})
    assert x0[4] == pytest.approx(2.0 * math.tan(0.3), rel=1e-14)


def test_under_determined_velocities_say_which_to_give(knife):
    _, ps = initial_problems(knife, {"x": 0, "y": 0, "phi": 0.3, "dot(x)": 2.0})
    assert len(ps) == 1
    assert "under-determined" in ps[0].message and "dot(phi)" in ps[0].message.split("for example")[1]


def test_under_determined_rolling_disk_needs_two(tmp_path):
    p = compile_eq(derive(load_system("rolling_disk"), ["lagrange_dalembert"]).primary)
    _, ps = initial_problems(p, {"x": 0, "y": 0, "theta": 0, "phi": 0})
    assert "fix only 2 of the 4" in ps[0].message and "give 2 more" in ps[0].message
    x0 = initial_state(p, {"x": 0, "y": 0, "theta": 0, "phi": 0.5, "dot(theta)": 2, "dot(phi)": 1})
    assert x0[4:6] == pytest.approx([2 * math.cos(0.5), 2 * math.sin(0.5)], rel=1e-14)   # R = 1


def test_inconsistent_velocities_name_the_constraint_and_residual(knife):
    _, ps = initial_problems(knife, {"x": 0, "y": 0, "phi": 0.0, "dot(x)": 1, "dot(y)": 0.5, "dot(phi)": 1})
    assert len(ps) == 1
    # residual of dot(x) sin(phi) - dot(y) cos(phi) at phi = 0 is -dot(y) = -0.5
    assert "no_side_slip" in ps[0].message and "-0.5" in ps[0].message


def test_positions_off_a_kept_holonomic_constraint(pendulum):
    with pytest.raises(InputError) as exc:
        initial_state(pendulum, {"x": 0.8, "y": -0.8, "dot(x)": 0.0})
    assert "rod" in str(exc.value) and "project: true" in str(exc.value)
    x0 = initial_state(pendulum, {"x": 0.8, "y": -0.8, "dot(x)": 0.0}, project=True)
    # minimum-norm (M = m I: Euclidean) projection of (0.8, -0.8) onto the circle: the radial point
    assert x0[:2] == pytest.approx([1 / math.sqrt(2), -1 / math.sqrt(2)], abs=1e-13)
    assert x0[3] == pytest.approx(0.0, abs=1e-13)      # dot(y) solved from x dot(x) + y dot(y) = 0


# -- stabilization ------------------------------------------------------------------------------
def test_projection_keeps_residuals_at_roundoff(pendulum):
    x0 = initial_state(pendulum, {"x": 0.6, "y": -0.8, "dot(x)": 0.0})
    loose = dict(method="RK45", rtol=1e-5, atol=1e-7, t_end=10.0)
    free = integrate(pendulum, spec(**loose), x0)
    proj = integrate(pendulum, spec(stabilize="projection", **loose), x0)
    d_free = constraint_drift(pendulum, free)[0]
    d_proj = constraint_drift(pendulum, proj)[0]
    assert d_free["position"] > 1e-6              # the twin: without projection the rod stretches
    assert d_proj["position"] < 1e-12 and d_proj["velocity"] < 1e-12


def test_projection_of_a_state_is_minimum_norm(pendulum):
    x = np.array([1.2, 0.1, 0.3, 0.4])
    y = project_state(pendulum, 0.0, x)
    r = math.hypot(1.2, 0.1)
    assert y[:2] == pytest.approx([1.2 / r, 0.1 / r], abs=1e-14)   # radial, for a Euclidean metric
    n = y[:2]
    assert y[2:] == pytest.approx(np.array([0.3, 0.4]) - np.dot([0.3, 0.4], n) * n, abs=1e-14)


def test_baumgarte_damps_the_drift(pendulum):
    x0 = initial_state(pendulum, {"x": 0.6, "y": -0.8, "dot(x)": 0.0})
    loose = dict(method="RK45", rtol=1e-5, atol=1e-7, t_end=10.0)
    free = constraint_drift(pendulum, integrate(pendulum, spec(**loose), x0))[0]["position"]
    baum = constraint_drift(pendulum, integrate(pendulum, spec(stabilize="baumgarte", **loose), x0))[0]["position"]
    assert baum < free / 10


# -- every scipy method -------------------------------------------------------------------------
@pytest.mark.parametrize("method", ["RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA"])
def test_every_scipy_method_follows_the_closed_form(knife, method):
    # (97)-(105) with unit speed: phi = w t, x = sin(w t)/w, y = (1 - cos(w t))/w
    assert method in SOLVERS
    w = 0.8
    x0 = initial_state(knife, {"x": 0, "y": 0, "phi": 0, "dot(x)": 1, "dot(phi)": w})
    r = integrate(knife, spec(method=method, t_end=5.0, rtol=1e-9, atol=1e-11), x0)
    assert r.status == "ok" and r.nfev > 0
    t = r.t
    exact = np.column_stack((np.sin(w * t) / w, (1 - np.cos(w * t)) / w, w * t))
    assert np.max(np.abs(r.X[:, :3] - exact)) < 1e-5


# -- failures -----------------------------------------------------------------------------------
def test_failed_integration_keeps_the_partial_trajectory(tmp_path):
    path = tmp_path / "fall.yaml"
    path.write_text(FALL)
    p = compile_eq(derive(load_system(path)).primary)
    x0 = initial_state(p, {"x": 1.0, "dot(x)": 0.0})
    r = integrate(p, spec(t_end=3.0, samples=301), x0)
    # energy u^2/2 - 1/x = -1 gives the collision time t* = pi/(2 sqrt(2)) (Kepler's radial fall)
    t_star = math.pi / (2 * math.sqrt(2))
    assert r.status == "failed"
    assert abs(r.t_stopped - t_star) < 1e-6       # stopped where the domain ends, x -> 0
    assert "left the domain" in r.message and "x = " in r.message
    assert len(r.t) > 100 and r.t[-1] == pytest.approx(r.t_stopped)
    assert np.all(np.diff(r.X[:, 0][:100]) <= 0)          # the trajectory so far is the fall itself
    ok = integrate(p, spec(t_end=1.0, samples=50), x0)     # the twin: stopping before t* succeeds
    assert ok.status == "ok"


# -- nhrattle -----------------------------------------------------------------------------------
def _rattle(problem, x0, h, t_end, samples=400):
    return integrate(problem, spec(method="nhrattle", step=h, t_end=t_end, samples=samples), x0)


def test_nhrattle_keeps_the_constraint_exactly(inclined_knife):
    x0 = initial_state(inclined_knife, {"x": 0, "y": 0, "phi": 0, "dot(x)": 1, "dot(phi)": 1})
    r = _rattle(inclined_knife, x0, 0.05, 20.0)
    assert r.status == "ok"
    assert constraint_drift(inclined_knife, r)[0]["velocity"] < 1e-13


def test_nhrattle_is_second_order(inclined_knife):
    # energy error of a second-order symmetric method scales as h^2: halving h divides it by 4
    x0 = initial_state(inclined_knife, {"x": 0, "y": 0, "phi": 0, "dot(x)": 1, "dot(phi)": 1})
    e1 = energy_drift(inclined_knife, _rattle(inclined_knife, x0, 0.1, 10.0))[0]
    e2 = energy_drift(inclined_knife, _rattle(inclined_knife, x0, 0.05, 10.0))[0]
    assert 3.5 < e1 / e2 < 4.5


def test_nhrattle_energy_bounded_while_rk45_drifts(inclined_knife):
    x0 = initial_state(inclined_knife, {"x": 0, "y": 0, "phi": 0, "dot(x)": 1, "dot(phi)": 1})
    T = 40.0

    def growth(r):
        _, _, err = energy_drift(inclined_knife, r)
        early = np.max(err[r.t <= T])
        return np.max(err) / early

    rat = _rattle(inclined_knife, x0, 0.1, 10 * T, samples=2001)
    rk = integrate(inclined_knife, spec(method="RK45", rtol=1e-6, atol=1e-9, t_end=10 * T, samples=2001), x0)
    # a bounded error stays within a factor 2 of its level on [0, T]; a linear drift grows ~10x
    assert growth(rat) < 2.0
    assert growth(rk) > 5.0


DRIVEN = """\
name: driven
title: Oscillator with a time-dependent stiffness
parameters: {k: 1}
coordinates: [x]
kinetic: dot(x)**2/2
potential: k*(1 + cos(t)/2)*x**2/2
"""


def test_nhrattle_refuses_time_dependent_potentials_and_accepts_driving_forces(tmp_path):
    path = tmp_path / "driven.yaml"
    path.write_text(DRIVEN)
    p = compile_eq(derive(load_system(path)).primary)
    r = _rattle(p, np.array([1.0, 0.0]), 0.01, 1.0)
    assert r.status == "failed" and "the potential depend(s) explicitly on time" in r.message
    # the twin: a time-dependent *force* is fine; its work is integrated (trapezoid) along the steps
    cart = compile_eq(derive(load_system("cart_pendulum", {"F_amp": 1.0, "w_F": 2.0}), ["lagrange_dalembert"]).primary)
    x0 = initial_state(cart, {"x1": 0, "theta2": 0.3, "dot(x1)": 0, "dot(theta2)": 0})
    r = _rattle(cart, x0, 0.005, 5.0)
    assert r.status == "ok"
    drift, E, _ = energy_drift(cart, r)
    assert np.max(np.abs(E - E[0])) > 0.05          # the force does work ...
    assert drift < 1e-3                              # ... and the balance E - E(0) - W closes to O(h^2)


def test_nhrattle_is_time_reversible(inclined_knife):
    # the scheme is symmetric: N steps forward, velocities flipped, N steps forward again return
    # to the start (up to the Newton tolerance), which an explicit Runge-Kutta step does not do
    x0 = initial_state(inclined_knife, {"x": 0, "y": 0, "phi": 0.2, "dot(x)": 1, "dot(phi)": 0.7})
    fwd = _rattle(inclined_knife, x0, 0.05, 5.0, samples=11)
    back0 = fwd.X[-1].copy()
    back0[3:] *= -1
    back = _rattle(inclined_knife, back0, 0.05, 5.0, samples=11)
    end = back.X[-1].copy()
    end[3:] *= -1
    assert np.max(np.abs(end - x0)) < 1e-9
    rk = integrate(inclined_knife, spec(method="RK23", rtol=1e-3, atol=1e-6, t_end=5.0), x0)
    rk0 = rk.X[-1].copy()
    rk0[3:] *= -1
    rkb = integrate(inclined_knife, spec(method="RK23", rtol=1e-3, atol=1e-6, t_end=5.0), rk0)
    rk_end = rkb.X[-1].copy()
    rk_end[3:] *= -1
    assert np.max(np.abs(rk_end - x0)) > 1e-6            # the twin: not reversible


def test_domain_of_the_disc_equations_is_monitored():
    import sympy as sp
    from nhstudy.input.expr import parse
    from nhstudy.simulate import domain_functions
    eq = derive(load_system("pseudo_rigid_disc"), ["lagrange_dalembert"]).primary
    found = {(sp.expand(e), kind) for e, kind in domain_functions(eq)}
    det_b = parse("e*h - f*g")                     # the potential has 1/det(B)**2
    assert (det_b, "nonzero") in found or (-det_b, "nonzero") in found, found
    assert (parse("g**2 + h**2"), "positive") in found, found   # y = R*sqrt(g**2 + h**2)
    knife = derive(load_system("knife_edge"), ["lagrange_dalembert"]).primary
    assert domain_functions(knife) == []           # the twin: polynomial energy, nothing to watch


def test_disc_without_stiffness_leaves_the_domain_when_it_flattens():
    # mu = 0, B = diag(1, h): y = R h, T = 5/8 M R^2 dot(h)^2, V = M G R h, so h'' = -4 G / (5 R)
    # and h(t) = 1 - t/2 - 2 t^2/5 reaches 0 (det B = h -> 0, the contact height too) at t* below
    p = compile_eq(derive(load_system("pseudo_rigid_disc", {"mu": 0.0}), ["lagrange_dalembert"]).primary)
    x0 = initial_state(p, {"x": 0, "e": 1, "f": 0, "g": 0, "h": 1, "dot(e)": 0, "dot(f)": 0, "dot(g)": 0,
                           "dot(h)": -0.5})
    r = integrate(p, spec(t_end=10.0), x0)
    t_star = (-0.5 + math.sqrt(0.25 + 1.6)) / 0.8
    assert r.status == "failed" and "left the domain" in r.message
    assert abs(r.t_stopped - t_star) < 1e-3
    assert r.X[-1, 9] == pytest.approx(-0.5 - 0.8 * r.t_stopped, rel=1e-8)     # dot(h) on the closed form
    stiff = integrate(compile_eq(derive(load_system("pseudo_rigid_disc"), ["lagrange_dalembert"]).primary),
                      spec(t_end=3.0), x0)
    assert stiff.status == "ok"                    # the twin: with mu = 1 the 1/det(B)^2 barrier holds


def test_nhrattle_on_a_kept_holonomic_constraint_is_rattle(pendulum):
    # with a holonomic rod the scheme is classical RATTLE: phi(q) = 0 and its derivative hold at every
    # step, and the energy error is bounded and second order
    x0 = initial_state(pendulum, {"x": 0.6, "y": -0.8, "dot(x)": 0.0})
    e, d = [], []
    for h in (0.02, 0.01):
        r = _rattle(pendulum, x0, h, 30.0)
        e.append(energy_drift(pendulum, r)[0])
        d.append(constraint_drift(pendulum, r)[0])
    assert 3.5 < e[0] / e[1] < 4.5
    assert max(x["position"] for x in d) < 1e-12 and max(x["velocity"] for x in d) < 1e-13


def test_step_size_collapse_at_a_singular_mass_matrix(tmp_path):
    # T = x^2 dot(x)^2 / 2: the energy x^2 u^2 / 2 = 1/2 gives x x' = -1, x^2 = 1 - 2t, so the
    # inertia vanishes at t = 1/2, where u' = -u^2/x blows up
    path = tmp_path / "sing.yaml"
    path.write_text("name: sing\ncoordinates: [x]\nkinetic: x**2*dot(x)**2/2\n")
    p = compile_eq(derive(load_system(path)).primary)
    for method in ("DOP853", "Radau"):
        r = integrate(p, spec(method=method, t_end=2.0), np.array([1.0, -1.0]))
        assert r.status == "failed" and abs(r.t_stopped - 0.5) < 1e-6, (method, r.t_stopped)
        assert "step size" in r.message and "mass matrix is (nearly) singular" in r.message
        inside = r.t < 0.49
        assert np.allclose(r.X[inside, 0], np.sqrt(1 - 2 * r.t[inside]), rtol=1e-6)   # the path so far
