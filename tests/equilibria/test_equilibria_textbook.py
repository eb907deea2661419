"""A textbook stability result of a rolling body: the upright rolling coin.

Routh (Advanced Dynamics of a System of Rigid Bodies, art. 244), and K. T. McDonald, "The Rolling
Motion of a Disk on a Horizontal Plane", arXiv:physics/0008227, sec. 2.5 (oscillation about steady
motion); stated explicitly in H. Nakanishi, "Rolling Coin on the Floor"
(http://hnakanishi.cloudfree.jp/ThreeJS/Rolling_Coin/Rolling_Coin_eng.html): without dissipation
upright rolling is unstable if |omega| < omega_c = sqrt(g/(3a)). A thin uniform disc of radius R
rolling upright in a straight line with spin rate Omega is stable iff Omega^2 > g/(3R).
For a disc with moments of inertia I_d (diameter) and I_a (axis), linearizing the tilt theta and
the heading rate about upright rolling (R = radius, m = mass),

    (I_d + m R^2) theta'' = m g R theta - (I_a + m R^2) Omega psi',    I_d psi'' = I_a Omega theta',

gives lambda^2 = (m g R I_d - I_a (I_a + m R^2) Omega^2) / (I_d (I_d + m R^2)) besides two zero
eigenvalues (spin rate and heading, both conserved), so the threshold is
Omega_c^2 = m g R I_d / (I_a (I_a + m R^2)) = g / (3 R) when I_d = m R^2/4, I_a = m R^2/2.
The tool knows none of this: it derives the coin from systems/rolling_coin.yaml.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from nhstudy import derive, load_system
from nhstudy.equilibria import EquilibriumSpec, FamilySpec, solve_entry
from nhstudy.input.expr import parse

COIN = Path(__file__).resolve().parents[2] / "systems" / "rolling_coin.yaml"
SYMS = ("x_translation", "y_translation", "heading", "spin")


def _upright(values, start):
    fam = FamilySpec("spin_rate", "expr", expr=parse("dot(phi)"), start=start, values=tuple(values))
    return EquilibriumSpec("upright", relative=True, symmetries=SYMS, pin={"x": 0, "y": 0, "psi": 0, "phi": 0},
                           pin_velocity={"psi": 0.0}, guess={"theta": 0.0}, guess_velocity={"phi": start, "x": start},
                           omega={"spin": start, "x_translation": start}, family=fam)


def _lambda2(p, omega):
    return (p["m"] * p["g"] * p["R"] * p["I_d"] - p["I_a"] * (p["I_a"] + p["m"] * p["R"] ** 2) * omega**2) / (
        p["I_d"] * (p["I_d"] + p["m"] * p["R"] ** 2))


@pytest.mark.parametrize("params", [{}, {"g": 2.0, "R": 0.5, "I_d": 0.0625, "I_a": 0.125}])
def test_upright_coin_stability_threshold_matches_routh(params):
    model = load_system(COIN, params or None)
    p = model.parameter_values
    eqs = derive(model, ["lagrange_dalembert"]).primary
    critical = math.sqrt(p["m"] * p["g"] * p["R"] * p["I_d"] / (p["I_a"] * (p["I_a"] + p["m"] * p["R"] ** 2)))
    assert critical == pytest.approx(math.sqrt(p["g"] / (3 * p["R"])), rel=1e-12)     # uniform thin disc
    values = [round(x, 10) for x in np.linspace(0.613 * critical, 1.4 * critical, 56)]   # Omega_c off the grid
    rec = solve_entry(model, eqs, _upright(values, values[-1]), p)
    pts = [q for q in rec["points"] if q["branch"] == 0]
    assert all(q["status"] == "ok" for q in pts)
    for q in pts:
        assert abs(q["state"]["theta"]) < 1e-10 and q["dimension"] == 4
        assert q["state"]["dot(x)"] == pytest.approx(p["R"] * q["family"], rel=1e-10)   # rolling without slip
        lam2 = _lambda2(p, q["family"])
        ev = sorted(q["eigenvalues"], key=lambda e: -abs(complex(*e)))
        if lam2 > 0:
            assert max(e[0] for e in ev) == pytest.approx(math.sqrt(lam2), rel=1e-7)
        else:
            assert max(e[1] for e in ev) == pytest.approx(math.sqrt(-lam2), rel=1e-7)
        assert all(abs(complex(*e)) < 1e-6 for e in ev[2:])          # the two conserved directions
    # the tool's boundary: between the last unstable and the first stable spin rate
    unstable = [q["family"] for q in pts if q["stability"] == "unstable"]
    stable = [q["family"] for q in pts if q["stability"] == "spectrally_stable"]
    assert unstable and stable and max(unstable) < min(stable)
    boundary = 0.5 * (max(unstable) + min(stable))
    assert boundary == pytest.approx(critical, rel=0.01)
    assert rec["unstable_intervals"][0][1] == max(unstable) and rec["stable_intervals"][0][0] == min(stable)


def test_too_few_pins_are_reported():
    """Without dot(psi) pinned the upright rollings sit in a larger set (the steady circular rollings
    of any small tilt): the record warns instead of trusting the continuation; with the pin it does not."""
    model = load_system(COIN)
    eqs = derive(model, ["lagrange_dalembert"]).primary
    good = _upright([2.0, 2.1], 2.0)
    loose = EquilibriumSpec(**{**good.__dict__, "pin_velocity": {}})
    assert solve_entry(model, eqs, good, model.parameter_values)["warnings"] == []
    warn = solve_entry(model, eqs, loose, model.parameter_values)["warnings"]
    assert len(warn) == 1 and "not isolated" in warn[0] and "1 more free direction" in warn[0]


@pytest.mark.parametrize("alpha, found", [(0.0, True), (0.3, False)])
def test_knife_edge_straight_motion_only_on_the_level_plane(alpha, found):
    """On the level plane the blade slides straight at any speed (a relative equilibrium of the
    translations); on an incline gravity along the blade accelerates it: no steady motion, and the
    record says the x translation is no symmetry there."""
    model = load_system(COIN.parent / "knife_edge.yaml", {"alpha": alpha})
    eqs = derive(model, ["lagrange_dalembert"]).primary
    fam = FamilySpec("speed", "expr", expr=parse("dot(x)"), start=1.0, values=(1.0, 2.0))
    spec = EquilibriumSpec("straight", relative=True, symmetries=("x_translation", "y_translation"),
                           pin={"x": 0.0, "y": 0.0, "phi": 0.0}, guess_velocity={"x": 1.0},
                           omega={"x_translation": 1.0}, family=fam)
    rec = solve_entry(model, eqs, spec, model.parameter_values)
    ok = [p["status"] == "ok" for p in rec["points"]]
    if found:
        assert all(ok) and rec["warnings"] == []
        assert [p["omega"]["x_translation"] for p in rec["points"]] == pytest.approx([1.0, 2.0], abs=1e-12)
        assert all(p["stability"] == "spectrally_stable" for p in rec["points"])
    else:
        assert not any(ok) and "residual" in rec["points"][0]["reason"]
        assert any("'x_translation' is not a symmetry" in w for w in rec["warnings"])


def test_tilted_coin_circles_are_steady_motions():
    """Steady circular rolling of a tilted coin (heading rate pinned to 1, family in the tilt): from
    a found point the unreduced equations keep tilt, spin rate and heading rate constant, and the
    centre moves on a circle of the radius the group velocities give, |v| / dot(psi)."""
    from scipy.integrate import solve_ivp

    from nhstudy.numeric import compile as compile_problem
    model = load_system(COIN)
    eqs = derive(model, ["lagrange_dalembert"]).primary
    fam = FamilySpec("tilt", "expr", expr=parse("theta"), start=0.3, values=(0.3, 0.5))
    spec = EquilibriumSpec("circular", relative=True, symmetries=SYMS, pin={"x": 0, "y": 0, "psi": 0, "phi": 0},
                           pin_velocity={"psi": 1.0}, guess={"theta": 0.3},
                           guess_velocity={"phi": 5, "psi": 1, "x": 5},
                           omega={"heading": 1, "spin": 5, "x_translation": 5}, family=fam)
    rec = solve_entry(model, eqs, spec, model.parameter_values)
    problem = compile_problem(eqs, model.parameter_values)
    names = [s.name for s in eqs.q + eqs.u]
    for p in rec["points"]:
        assert p["status"] == "ok" and p["state"]["theta"] == pytest.approx(p["family"], abs=1e-12)
        x0 = np.array([p["state"][n] for n in names])
        sol = solve_ivp(problem.rhs, (0, 3.0), x0, method="DOP853", rtol=1e-12, atol=1e-13, dense_output=True)
        X = sol.sol(np.linspace(0, 3.0, 31))
        i = {n: k for k, n in enumerate(names)}
        for n in ("theta", "dot(theta)", "dot(psi)", "dot(phi)"):
            assert np.max(np.abs(X[i[n]] - x0[i[n]])) < 1e-8, n
        assert np.max(np.abs(X[i["psi"]] - np.linspace(0, 3.0, 31))) < 1e-8          # heading rate 1
        speed = math.hypot(p["omega"]["x_translation"], p["omega"]["y_translation"])
        centre = np.array([0.0, p["omega"]["x_translation"] / p["omega"]["heading"]])   # rotation about it
        radius = np.hypot(X[i["x"]] - centre[0], X[i["y"]] - centre[1])
        assert np.max(np.abs(radius - speed / abs(p["omega"]["heading"]))) < 1e-7
