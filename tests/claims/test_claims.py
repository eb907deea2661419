"""Claims written by hand from first principles: those that must be confirmed and their refuted twins.

Every expected value below is derived by hand in the comment next to it, never copied from the
tool's output.
"""
import pathlib

import pytest
import sympy as sp

from nhstudy.claims import check_model, claims_failed
from nhstudy.input.expr import parse
from nhstudy.input.model import load_system

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def knife():
    return load_system(ROOT / "systems" / "knife_edge.yaml")


@pytest.fixture(scope="module")
def cart():
    return load_system(ROOT / "systems" / "cart_pendulum.yaml")


@pytest.fixture(scope="module")
def particle(tmp_path_factory):
    p = tmp_path_factory.mktemp("sys") / "particle.yaml"
    p.write_text("name: particle\nparameters: {m: 2}\ncoordinates: [x]\nkinetic: m/2*dot(x)**2\n")
    return load_system(p)


def one(model, claim, **kw):
    (rec,) = check_model(model, [claim], **kw)
    return rec


def same(text, expected):
    return sp.simplify(parse(text) - parse(expected)) == 0


# -- rate / integral: knife edge, L = m/2 (x'^2 + y'^2) + J/2 phi'^2, V = -m g sin(alpha) x,
#    constraint x' sin(phi) - y' cos(phi) = 0 -------------------------------------------------------

def test_rate_of_turning_rate_is_zero(knife):
    # the constraint force is normal to the blade through the contact point: no torque, so phi'' = 0
    rec = one(knife, {"name": "phi''", "rate": "dot(phi)", "equals": 0})
    assert rec["verdict"] == "confirmed" and rec["measured"] == 0.0


def test_rate_of_x_is_its_velocity(knife):
    rec = one(knife, {"name": "x'", "rate": "x", "equals": "dot(x)"})
    assert rec["verdict"] == "confirmed"


def test_rate_of_speed_along_blade(knife):
    # v = x' cos(phi) + y' sin(phi); v' = a.(cos, sin) + phi' (-x' sin + y' cos) = a.(cos, sin) on the
    # constraint, and m a.(cos, sin) = m g sin(alpha) cos(phi) (the constraint force is normal to it)
    rec = one(knife, {"name": "v'", "rate": "dot(x)*cos(phi) + dot(y)*sin(phi)",
                      "equals": "g*sin(alpha)*cos(phi)"})
    assert rec["verdict"] == "confirmed"


def test_rate_refuted_with_its_difference(knife):
    # claimed v' = 0 on a plane inclined at alpha = 0.3: wrong by exactly g sin(alpha) cos(phi)
    rec = one(knife.with_parameters({"alpha": 0.3}),
              {"name": "v' = 0", "rate": "dot(x)*cos(phi) + dot(y)*sin(phi)", "equals": 0})
    assert rec["verdict"] == "refuted"
    assert same(rec["difference"], "-g*sin(alpha)*cos(phi)")


def test_rate_of_x_velocity_refuted(knife):
    # x'' = -phi' v sin(phi) + g sin(alpha) cos(phi)^2 on the constraint: not 0 for random states
    rec = one(knife, {"name": "x'' = 0", "rate": "dot(x)", "equals": 0})
    assert rec["verdict"] == "refuted" and rec["measured"] > 1e-3


def test_integral_energy_confirmed_and_momentum_refuted(knife):
    recs = check_model(knife, [
        {"name": "E", "integral": "m/2*(dot(x)**2 + dot(y)**2) + J/2*dot(phi)**2 - m*g*sin(alpha)*x"},
        {"name": "p_x", "integral": "m*dot(x)"},   # the constraint force has an x component
    ])
    assert [r["verdict"] for r in recs] == ["confirmed", "refuted"]


# -- matrix ---------------------------------------------------------------------------------------

def test_mass_matrix_and_its_wrong_twin(knife):
    ok = one(knife, {"name": "M", "matrix": "mass_matrix", "equals": [["m", 0, 0], [0, "m", 0], [0, 0, "J"]]})
    bad = one(knife, {"name": "M'", "matrix": "mass_matrix", "equals": [["m", 0, 0], [0, "2*m", 0], [0, 0, "J"]]})
    assert ok["verdict"] == "confirmed"
    assert bad["verdict"] == "refuted"
    assert set(bad["difference"]) == {"[1][1]"} and same(bad["difference"]["[1][1]"], "m")


def test_cart_pendulum_39_to_41(cart):
    # x2 = x1 + b sin(theta2) + a, y2 = -b cos(theta2): T = (m1 + m2)/2 x1'^2 + m2 b cos(theta2) x1' theta2'
    # + (I2 + m2 b^2)/2 theta2'^2; Christoffel symbols give C12 = -m2 b theta2' sin(theta2); V = -m2 g b cos
    recs = check_model(cart, [
        {"name": "(39)", "matrix": "mass_matrix",
         "equals": [["m1 + m2", "m2*b*cos(theta2)"], ["m2*b*cos(theta2)", "I2 + m2*b**2"]]},
        {"name": "(40)", "matrix": "coriolis", "equals": [[0, "-m2*b*dot(theta2)*sin(theta2)"], [0, 0]]},
        {"name": "(41) g", "matrix": "gravity", "equals": [0, "m2*g*b*sin(theta2)"]},
        {"name": "(41) u", "matrix": "inputs", "equals": ["F", "T"], "assume": {"F_amp": 0, "T_amp": 0}},
        {"name": "(41) u, with the oscillating parts", "matrix": "inputs", "equals": ["F", "T"]},
    ])
    assert [r["verdict"] for r in recs] == ["confirmed"] * 4 + ["refuted"]
    assert same(recs[4]["difference"]["x1"], "-F_amp*sin(w_F*t)")


def test_cart_multipliers_35_and_double_counted_gravity_32(cart):
    # all four constraints kept: y1 = 0 holds body 1 up against gravity, lambda_1 = m1 g; theta1 = 0
    # carries no torque, lambda_2 = 0. Gravity is in V, so the generalized force on y_k is 0, not m_k g.
    recs = check_model(cart, [
        {"name": "(35)", "matrix": "multipliers", "keep_holonomic": True,
         "equals": {"f1_slider_height": "m1*g", "f2_slider_angle": 0}},
        {"name": "(32)", "matrix": "forces", "keep_holonomic": True, "assume": {"F_amp": 0, "T_amp": 0},
         "equals": {"x1": "F", "y1": "m1*g", "theta1": 0, "x2": 0, "y2": "m2*g", "theta2": "T"}},
    ])
    assert recs[0]["verdict"] == "confirmed"
    assert recs[1]["verdict"] == "refuted"
    assert set(recs[1]["difference"]) == {"y1", "y2"}
    assert same(recs[1]["difference"]["y1"], "m1*g") and same(recs[1]["difference"]["y2"], "m2*g")


def test_hamiltonian_in_momenta(knife):
    ok = one(knife, {"name": "H", "matrix": "hamiltonian", "equals": "(p_x**2 + p_y**2)/(2*m) + p_phi**2/(2*J) "
                                                                     "- m*g*sin(alpha)*x"})
    bad = one(knife, {"name": "H'", "matrix": "hamiltonian", "equals": "(p_x**2 + p_y**2)/(2*m) + p_phi**2/(2*J)"})
    assert ok["verdict"] == "confirmed"
    assert bad["verdict"] == "refuted" and same(bad["difference"], "m*g*sin(alpha)*x")


# -- hamilton_jacobi: free particle H = p^2/(2m) --------------------------------------------------

def test_hamilton_jacobi_free_particle(particle):
    # S = m (x - x0)^2 / (2 t): S_t = -m (x - x0)^2/(2 t^2) = -(S_x)^2/(2m); its velocity field
    # (x - x0)/t has material acceleration -(x-x0)/t^2 + (x-x0)/t^2 = 0 = x''
    ok = one(particle, {"name": "S", "hamilton_jacobi": "m*(x - x0)**2/(2*t)", "constants": ["x0"],
                        "generates": True})
    full = one(particle, {"name": "S2", "hamilton_jacobi": "alpha*x - alpha**2*t/(2*m)", "constants": ["alpha"],
                          "generates": True})
    # twice that S: S_t + H = -m (x-x0)^2/t^2 + 2 m (x-x0)^2/t^2 = m (x - x0)^2 / t^2
    bad = one(particle, {"name": "2S", "hamilton_jacobi": "m*(x - x0)**2/t", "constants": ["x0"]})
    assert ok["verdict"] == "confirmed" and ok["generates"] == "confirmed"
    assert full["verdict"] == "confirmed"
    assert bad["verdict"] == "refuted" and same(bad["difference"], "m*(x - x0)**2/t**2")


def test_hamilton_jacobi_knife_edge_112(knife):
    # the paper's (112) solves the HJ equation of its own (120) but not of H = (p_x^2+p_y^2+p_phi^2)/2
    S = "phi*a1 + x*a2 + y*a3 - a1**2*t/2 - a2**2*sin(phi)/2 - a3**2*cos(phi)/2"
    rec = one(knife, {"name": "(112)", "hamilton_jacobi": S, "constants": ["a1", "a2", "a3"],
                      "assume": {"m": 1, "J": 1, "alpha": 0},
                      "hamiltonian": "(p_phi + (p_x**2*cos(phi) - p_y**2*sin(phi))/2)**2/2"})
    assert rec["verdict"] == "refuted" and rec["with_claimed_hamiltonian"] == "confirmed"
    # S_t + H: -a1^2/2 + (a2^2 + a3^2)/2 + (a1 - a2^2 cos/2 + a3^2 sin/2)^2/2
    assert same(rec["difference"], "-a1**2/2 + (a2**2 + a3**2)/2 + (a1 - a2**2*cos(phi)/2 + a3**2*sin(phi)/2)**2/2")


# -- solution -------------------------------------------------------------------------------------

def test_solution_knife_edge_and_wrong_twin(knife):
    # phi = w t + b1, (x', y') = v (cos phi, sin phi): on the constraint, phi'' = 0, v' = 0 (alpha = 0)
    good = {"phi": "w*t + b1", "x": "v*sin(w*t + b1)/w + b2", "y": "-v*cos(w*t + b1)/w + b3"}
    bad = dict(good, x="v*sin(w*t + b1)/w + b2*t")   # drifts off the blade direction
    recs = check_model(knife, [
        {"name": "ok", "solution": good, "constants": ["v", "w", "b1", "b2", "b3"], "assume": {"alpha": 0}},
        {"name": "bad", "solution": bad, "constants": ["v", "w", "b1", "b2", "b3"], "assume": {"alpha": 0}},
    ])
    assert [r["verdict"] for r in recs] == ["confirmed", "refuted"]


# -- must_hold ------------------------------------------------------------------------------------

def test_must_hold_marks_failure(knife):
    recs = check_model(knife, [
        {"name": "a", "rate": "dot(x)", "equals": 0, "must_hold": True},
        {"name": "b", "rate": "dot(x)", "equals": 0},
        {"name": "c", "rate": "dot(phi)", "equals": 0, "must_hold": True},
    ])
    assert [r["failed"] for r in recs] == [True, False, False]
    assert claims_failed(recs) and not claims_failed(recs[1:])


# -- value / stability against equilibrium records -------------------------------------------------

def _records():
    # two hand-made points of a family (results.json form): states and verdicts chosen here
    return {"belt": {"points": [
        {"family": 0.4, "state": {"x": 0, "y": 0, "phi": 0.0, "dot(x)": 2.0, "dot(y)": 0.0, "dot(phi)": 0.0},
         "stability": "unstable", "max_real": 0.3},
        {"family": 0.6, "state": {"x": 0, "y": 0, "phi": 0.0, "dot(x)": 3.0, "dot(y)": 0.0, "dot(phi)": 0.0},
         "stability": "spectrally_stable", "max_real": 0.0},
        {"family": 0.8, "state": None}]}}


def test_value_and_stability(knife):
    eqs = _records()
    recs = check_model(knife, [
        {"name": "speed", "value": "dot(x)**2", "at": "belt", "equals": 4, "range": [0.3, 0.5]},
        {"name": "speed wrong", "value": "dot(x)**2", "at": "belt", "equals": 4},
        {"name": "with a definition", "value": "speed2 - 5*rho", "at": "belt", "equals": 0, "range": [0.5, 0.7]},
        {"name": "unstable all", "stability": "belt", "equals": "unstable"},
        {"name": "unstable low", "stability": "belt", "equals": "unstable", "range": [0.3, 0.5]},
        {"name": "stable any", "stability": "belt", "equals": "stable", "for": "any"},
    ], equilibria=eqs, definitions={"speed2": "dot(x)**2", "rho": "dot(x)*3/5"})
    v = {r["name"]: r for r in recs}
    assert v["speed"]["verdict"] == "confirmed"
    assert v["speed wrong"]["verdict"] == "refuted" and v["speed wrong"]["measured"] == pytest.approx(5.0)
    # speed2 - 5 rho = 9 - 5 * 9/5 = 0 at the point with dot(x) = 3
    assert v["with a definition"]["verdict"] == "confirmed"
    assert v["unstable all"]["verdict"] == "refuted"
    assert v["unstable low"]["verdict"] == "confirmed"
    assert v["stable any"]["verdict"] == "confirmed"


# -- bracket: pseudo-rigid disc ---------------------------------------------------------------------

@pytest.fixture(scope="module")
def disc():
    return load_system(ROOT / "systems" / "pseudo_rigid_disc.yaml")


def test_disc_bracket_x_xdot(disc):
    # By hand on TQ' (metric block of x: M, decoupled): [x, x'] = -1/M (thesis sign), [x, tau*phi] = 0,
    # [x', tau*phi] = 1/M, [x', c] = 0, [c, tau*phi] = 1/M + 4/M = 5/M for c = x' - R(g e' + h f')/rho.
    # (3.45): {x, x'} = -1/M + (0 - (1/M)(-1/M)) / (5/M) = -4/(5M).
    recs = check_model(disc, [
        {"name": "{x, x'}", "bracket": ["x", "dot(x)"], "equals": "-4/(5*M)"},
        {"name": "[x, x']", "bracket": ["x", "dot(x)"], "type": "poisson", "equals": "-1/M"},
        {"name": "{x, x'} = [x, x']", "bracket": ["x", "dot(x)"], "equals": "-1/M"},
        {"name": "[c, tau*phi]", "bracket": ["dot(x) - R*(g*dot(e) + h*dot(f))/sqrt(g**2 + h**2)"] * 2,
         "type": "pairing", "equals": "5/M"},
    ])
    assert [r["verdict"] for r in recs] == ["confirmed", "confirmed", "refuted", "confirmed"]
    assert same(recs[2]["difference"], "-1/(5*M)")


def test_disc_invariant_rates_identity_and_trace(disc):
    # d/dt (g^2 + h^2) = 2 (g g' + h h') on every motion, so the thesis's (3.187) 10 sigma10 is off by
    # 8 sigma10; the no-slip constraint x' = R (g e' + h f')/rho is sigma9 = sigma17 rho8 / R on D
    recs = check_model(disc, [
        {"name": "2 sigma10", "rate": "sigma8", "equals": "2*sigma10"},
        {"name": "(3.187)", "rate": "sigma8", "equals": "10*sigma10", "trace": ["2 sigma10", "(3.181)"]},
        {"name": "(3.181)", "identity": "sigma9", "equals": "sigma17*rho8/R", "where": "distribution"},
        {"name": "(3.181) off D", "identity": "sigma9", "equals": "sigma17*rho8/R"},
    ], definitions={"rho8": "sqrt(g**2 + h**2)"})
    v = {r["name"]: r for r in recs}
    assert v["2 sigma10"]["verdict"] == "confirmed"
    assert v["(3.187)"]["verdict"] == "refuted"
    assert same(v["(3.187)"]["difference"], "8*(g*dot(g) + h*dot(h))")
    assert "every traced step is confirmed, so the difference first appears in this claim" in v["(3.187)"]["detail"]
    assert v["(3.181)"]["verdict"] == "confirmed"
    assert v["(3.181) off D"]["verdict"] == "refuted"     # the identity needs the constraint
