"""Symmetry verification, invariance of declared functions and rates along the flow.

Expected values are derived by hand from the tangent lift L_xi F = xi.dF/dq + (dxi/dq u).dF/du:
  * disc, xi = d/de: only V depends on e, L_xi V = dV/de = mu M (e - h/(e h - f g)^3).
  * disc, xi = h d/dg - g d/dh (a rotation of (g, h) alone): rho is kept, but the no-slip row
    c = xdot - R (g edot + h fdot)/rho gives L_xi c = R (g fdot - h edot)/rho.
  * disc body rotation xi = (f, -e, h, -g) on (e, f, g, h), lift (fdot, -edot, hdot, -gdot):
    L_xi (e gdot + h fdot) = f gdot - g fdot + e hdot - h edot  (the thesis's sigma4, (3.151)),
    L_xi (e gdot + f hdot) = f gdot - e hdot + e hdot - f gdot = 0   (the file's sigma4).
  * knife edge: V = -m g sin(alpha) x, so L_{d/dx} V = -m g sin(alpha).
  * d/dt (g^2 + h^2) = 2 (g gdot + h hdot) = 2 sigma10 (the thesis's (3.187) says 10 sigma10).
  * knife edge: J phi'' = 0 (the constraint force has no phi component), and with
    E = m/2 v^2 + J/2 phidot^2 - m g sin(alpha) x conserved, d/dt (xdot^2 + ydot^2) = 2 g sin(alpha) xdot.
"""
import json

import pytest
import sympy as sp

from nhstudy.input.expr import parse, sym, vel
from nhstudy.input.model import load_system
from nhstudy.checks.symmetry import (SymmetryError, check_symmetry, distribution_substitution, invariance_defect, rate,
                              symmetry_records)

from conftest import SYSTEMS

e, f, g, h, x = (sym(c) for c in "efghx")
ed, fd, gd, hd, xd, yd = (vel(c) for c in "efghxy")
M, mu, R, m, G, alpha = (sym(c) for c in ("M", "mu", "R", "m", "g", "alpha"))


@pytest.fixture(scope="module")
def disc():
    return load_system(SYSTEMS / "pseudo_rigid_disc.yaml")


def _term(detail: str, label: str):
    start = detail.index(f"L_ξ {label} = ") + len(f"L_ξ {label} = ")
    return parse(detail[start:detail.index(" ≠ 0", start)])


def test_disc_symmetries_verified(disc):
    rec = symmetry_records(disc)
    for name in ("x_translation", "body_rotation"):
        s = rec["symmetries"][name]
        assert s["verified"] and s["generic"], s
        assert s["preserves"] == {"kinetic": True, "potential": True, "constraint contact": True,
                                  "constraint no_slip": True}
    json.dumps(rec)


def test_wrong_generator_reported_with_breaking_term(disc):
    s = check_symmetry(disc, {"e": 1})
    assert not s["verified"]
    assert s["preserves"] == {"kinetic": True, "potential": False, "constraint contact": True,
                              "constraint no_slip": True}
    hand = mu * M * (e - h / (e * h - f * g)**3)
    assert sp.simplify(_term(s["detail"], "V") - hand) == 0


def test_generator_breaking_the_nonholonomic_constraint(disc):
    s = check_symmetry(disc, {"g": "h", "h": "-g"})
    assert not s["verified"]
    assert s["preserves"]["constraint contact"] and s["preserves"]["kinetic"]
    assert not s["preserves"]["constraint no_slip"] and not s["preserves"]["potential"]
    hand = R * (g * fd - h * ed) / sp.sqrt(g**2 + h**2)
    assert sp.simplify(_term(s["detail"], "no_slip") - hand) == 0


def test_knife_edge_x_translation_depends_on_incline():
    tilted = load_system(SYSTEMS / "knife_edge.yaml", {"alpha": 0.3})
    s = check_symmetry(tilted, "x_translation")
    assert not s["verified"] and not s["preserves"]["potential"] and s["preserves"]["kinetic"]
    assert sp.simplify(_term(s["detail"], "V") + m * G * sp.sin(alpha)) == 0
    assert check_symmetry(tilted, "y_translation")["verified"]
    flat = load_system(SYSTEMS / "knife_edge.yaml", {"alpha": 0})
    s0 = check_symmetry(flat, "x_translation")
    assert s0["verified"] and not s0["generic"]      # holds at alpha = 0, not for every alpha


def test_declared_invariants_invariant_under_disc_symmetries(disc):
    rec = symmetry_records(disc)["invariants"]
    assert sorted(rec) == sorted(f"sigma{i}" for i in range(1, 18))
    for name, r in rec.items():
        assert r["invariant_under"] == {"x_translation": True, "body_rotation": True}, name


def test_thesis_sigma4_not_invariant_under_body_rotation(disc):
    d = invariance_defect(disc, "body_rotation", "e*dot(g) + h*dot(f)")
    assert sp.simplify(d - (f * gd - g * fd + e * hd - h * ed)) == 0
    assert invariance_defect(disc, "x_translation", "e*dot(g) + h*dot(f)") == 0
    assert invariance_defect(disc, "body_rotation", "e*dot(g) + f*dot(h)") == 0


def test_rate_of_sigma8_is_twice_sigma10(disc):
    r = rate(disc, "g**2 + h**2")
    assert sp.simplify(r - 2 * (g * gd + h * hd)) == 0
    assert sp.simplify(r - 10 * (g * gd + h * hd)) != 0          # the thesis's (3.187)


def test_rates_with_accelerations_knife_edge():
    model = load_system(SYSTEMS / "knife_edge.yaml")
    assert rate(model, "dot(phi)") == 0
    dist = distribution_substitution(model)
    hand = (2 * G * sp.sin(alpha) * xd).xreplace(dist)
    assert sp.simplify(rate(model, "dot(x)**2 + dot(y)**2") - hand) == 0
    assert sp.simplify(rate(model, "dot(x)**2 + dot(y)**2")) != 0


def test_unknown_symmetry_and_bad_generator_refused(disc):
    with pytest.raises(SymmetryError, match="no symmetry named 'spin'.*x_translation, body_rotation"):
        invariance_defect(disc, "spin", "x")
    with pytest.raises(SymmetryError, match="'z'"):
        check_symmetry(disc, {"z": 1})


def test_rate_agrees_with_the_bracket_flow(disc):
    """Second formulation: d/dt along z' = {E, z} (bracket) equals the Lagrange–d'Alembert rate."""
    import numpy as np

    from nhstudy.derive.bracket import bracket_structure, random_admissible_states
    from nhstudy.input.expr import TIME

    bs = bracket_structure(disc)
    values = {sym(k): v for k, v in disc.parameter_values.items()}
    states = random_admissible_states(disc, 4, seed=2, base={"e": 1.0, "h": 1.0}, spread=0.3)
    for f in ("dot(x)", "e*dot(h) - dot(g)*f", "dot(g)**2 + dot(h)**2"):
        ours = sp.lambdify((TIME,) + bs.z, rate(disc, f).xreplace(values), "numpy")
        theirs = sp.lambdify((TIME,) + bs.z, bs.rate(f).xreplace(values), "numpy")
        for s in states:
            z = [s[v.name] for v in bs.z]
            assert np.isclose(float(ours(0.0, *z)), float(theirs(0.0, *z)), rtol=1e-11, atol=1e-11)


def test_kept_holonomic_constraint_checked_on_the_constraint_set(tmp_path):
    """Pendulum in Cartesian coordinates, rod x^2 + y^2 = l^2 kept (two branches: not solvable
    uniquely).  Rotation: L T = 0, L rod = -2 x y + 2 x y = 0, L V = m g x (gravity breaks it).
    xi = (x^2 + y^2 - l^2) d/dx vanishes on the rod: L rod = 2 x phi = 0 there and
    L T = 2 m xdot (x xdot + y ydot) = 0 on its tangent bundle, though neither is zero off it.
    xi = d/dx breaks the rod: L rod = 2 x."""
    p = tmp_path / "pendulum.yaml"
    p.write_text("name: pendulum\nparameters: {m: 1.3, l: 0.8, g: 9.81}\ncoordinates: [x, y]\n"
                 "kinetic: m/2*(dot(x)**2 + dot(y)**2)\npotential: m*g*y\n"
                 "constraints:\n  holonomic:\n    - {name: rod, expr: x**2 + y**2 - l**2}\n")
    model = load_system(p)
    rot = check_symmetry(model, {"x": "-y", "y": "x"})
    assert rot["preserves"] == {"kinetic": True, "potential": False, "constraint rod": True}
    assert sp.simplify(_term(rot["detail"], "V") - m * G * x) == 0
    null = check_symmetry(model, {"x": "x**2 + y**2 - l**2"})
    assert null["verified"] and not null["generic"] and "numerically" in null["detail"]
    shift = check_symmetry(model, {"x": 1})
    assert not shift["preserves"]["constraint rod"]
    assert sp.simplify(_term(shift["detail"], "rod") - 2 * x) == 0
