"""The rigid-body front end against hand-written systems, hand derivations, brute force and the
literature: the same T, V and constraints as rolling_coin.yaml, the same Routh threshold in two
coordinate systems, Lagrange's equations of a pendulum, a bead on a spinning hoop and a pushed
pendulum written out by hand, contact points of convex shapes found by minimising the height over
the surface, and the Whipple bicycle's eigenvalues against Meijaard et al. (2007), Table 2."""
import math

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import minimize

from nhstudy import derive, load_system
from nhstudy.input.bodies.shapes import contact_offset
from nhstudy.equilibria.run import solve_entry
from nhstudy.equilibria.spec import validate_equilibria
from nhstudy.core.errors import Document, Problems
from nhstudy.input.expr import parse, sym

from conftest import SYSTEMS


def simplified_zero(e):
    return sp.simplify(sp.expand_trig(sp.sympify(e))) == 0


def write(tmp_path, name, text):
    p = tmp_path / f"{name}.yaml"
    p.write_text(text)
    return p


def family(model, entry):
    P = Problems(Document("test", [entry], {}))
    specs = validate_equilibria([entry], P, model=model)
    P.raise_if_any()
    eqs = derive(model, ["lagrange_dalembert"]).primary
    return solve_entry(model, eqs, specs[0], model.parameter_values)


# -- the rolling coin: body form = hand form ---------------------------------------------------------
def test_body_form_coin_has_the_hand_written_T_V_and_constraints():
    body, hand = load_system("rolling_coin_bodies"), load_system("rolling_coin")
    assert body.coordinates == hand.coordinates
    assert simplified_zero(body.kinetic - hand.kinetic)
    assert simplified_zero(body.potential - hand.potential)
    assert [c.name for c in body.nonholonomic] == ["roll_x", "roll_y"]
    for c, d in zip(body.nonholonomic, hand.nonholonomic):
        assert simplified_zero(c.expr - d.expr), (c.expr, d.expr)
    assert body.holonomic == ()     # the centre's height R cos(theta) keeps the rim on the plane
    assert "by construction" in body.bodies["contacts"][0]["detail"]


UPRIGHT = {"name": "upright", "symmetries": ["x_translation", "y_translation", "heading", "spin"],
           "pin": {"x": 0, "y": 0, "psi": 0, "phi": 0, "dot(psi)": 0},
           "family": {"name": "spin_rate", "expr": "dot(phi)", "values": {"from": 1.7, "to": 1.9, "num": 3},
                      "start": 1.9},
           "guess": {"theta": 0, "dot(phi)": 1.9, "dot(x)": 1.9}, "omega": {"spin": 1.9, "x_translation": 1.9}}


def test_body_form_coin_gives_routh_threshold_like_the_hand_form():
    # Routh (Advanced Dynamics, art. 244): upright rolling is stable iff Omega^2 > m g R I_d / (I_a (I_a + m R^2)),
    # g/(3R) for a uniform disc
    want = math.sqrt(9.81 * 0.25 / (0.5 * 1.5))
    found = []
    for name in ("rolling_coin_bodies", "rolling_coin"):
        rec = family(load_system(name), UPRIGHT)
        (change,) = rec["changes"]
        assert change["status"] == "ok" and change["to"] == "spectrally_stable"
        found.append(change["at"])
    assert found[0] == pytest.approx(found[1], abs=1e-8)
    assert found[0] == pytest.approx(want, abs=1e-8)


ISSUE_COIN = """
name: rolling_coin_contact
parameters: {m: 1, r: 1, g: 9.81}
coordinates: [x, y, psi, theta, phi]     # heading, tilt, spin
frames:                                  # N, the inertial frame, is given
  A: {parent: N, rotate: {axis: z, angle: psi}}
  B: {parent: A, rotate: {axis: x, angle: theta}}
  C: {parent: B, rotate: {axis: y, angle: phi}}    # or a body-fixed sequence, e.g. {sequence: ZXY, angles: [psi, theta, phi]}
points:
  P: {position: [x, y, 0], frame: N}             # the contact point
  G: {from: P, position: [0, 0, r], frame: B}    # the centre
bodies:
  coin: {frame: C, mass_center: G, mass: m, inertia: {principal: [m*r**2/4, m*r**2/2, m*r**2/4], frame: C}}
gravity: {vector: [0, 0, -g], frame: N}
contacts:
  - {kind: rolling, body: coin, point: P, surface: {plane: z}}    # no slip at P: generates the velocity constraints
symmetries:
  - {name: x_translation, generator: {x: 1}}
  - {name: y_translation, generator: {y: 1}}
  - {name: heading, generator: {x: -y, y: x, psi: 1}}
  - {name: spin, generator: {phi: 1}}
"""


def test_the_issue_example_in_contact_point_coordinates_has_the_same_threshold(tmp_path):
    # the file of the issue (contact-point coordinates: x, y couple with the angles in M)
    model = load_system(write(tmp_path, "rolling_coin_contact", ISSUE_COIN))
    d = derive(model)
    assert d.status["lagrange_dalembert"] == "ok"
    rows = {c.name: c.expr for c in model.nonholonomic}
    # the material point at P is at rest: dot(x) = r dot(phi) cos(psi), dot(y) = r dot(phi) sin(psi)
    x, y, psi, phi, r = (sym(n) for n in ("x", "y", "psi", "phi", "r"))
    assert simplified_zero(rows["coin_rolling_x"] - (parse("dot(x)") - r * parse("dot(phi)") * sp.cos(psi)))
    assert simplified_zero(rows["coin_rolling_y"] - (parse("dot(y)") - r * parse("dot(phi)") * sp.sin(psi)))
    entry = dict(UPRIGHT, guess={"theta": 0, "dot(phi)": 1.9, "dot(x)": 1.9},
                 omega={"spin": 1.9, "x_translation": 1.9})
    (change,) = family(model, entry)["changes"]
    assert change["at"] == pytest.approx(math.sqrt(9.81 / 3), abs=1e-8)


# -- Lagrange's equations by hand --------------------------------------------------------------------
PENDULUM = """
name: body_pendulum
parameters: {m: 2, l: 0.7, I: 0.1, g: 9.81, F: 0.3}
coordinates: [theta]
frames:
  link: {parent: N, rotate: {axis: z, angle: theta}}
points:
  G: {position: [0, -l, 0], frame: link}
bodies:
  bob: {frame: link, mass_center: G, mass: m, inertia: {principal: [I, I, I]}}
gravity: {vector: [0, -g, 0], frame: N}
loads:
  - {force: [F, 0, 0], point: G, frame: N}
"""

HAND_PENDULUM = """
name: hand_pendulum
parameters: {m: 2, l: 0.7, I: 0.1, g: 9.81, F: 0.3}
coordinates: [theta]
kinetic: (m*l**2 + I)/2*dot(theta)**2
potential: -m*g*l*cos(theta)
forces: {theta: F*l*cos(theta)}
"""


def test_body_pendulum_is_the_hand_pendulum(tmp_path):
    # T = (m l^2 + I)/2 theta'^2, V = -m g l cos(theta); a horizontal force F at the bob does
    # virtual work F d(l sin(theta)) = F l cos(theta) d(theta)
    body = load_system(write(tmp_path, "body_pendulum", PENDULUM))
    hand = load_system(write(tmp_path, "hand_pendulum", HAND_PENDULUM))
    assert simplified_zero(body.kinetic - hand.kinetic)
    assert simplified_zero(body.potential - hand.potential)
    assert simplified_zero(body.forces["theta"] - hand.forces["theta"])
    a, b = derive(body).primary, derive(hand).primary
    assert simplified_zero(a.mass_matrix[0, 0] - b.mass_matrix[0, 0])
    assert simplified_zero(a.forcing[0] - b.forcing[0])


HOOP = """
name: bead_on_hoop
parameters: {m: 1, R: 0.5, g: 9.81, Omega: 3}
coordinates: [theta]
frames:
  hoop: {parent: N, rotate: {axis: z, angle: Omega*t}}
points:
  B: {position: [R*sin(theta), 0, -R*cos(theta)], frame: hoop}
particles:
  bead: {point: B, mass: m}
gravity: {vector: [0, 0, -g], frame: N}
"""


def test_bead_on_a_spinning_hoop_has_the_hand_equation(tmp_path):
    # T = m/2 (R^2 theta'^2 + Omega^2 R^2 sin^2 theta), V = -m g R cos(theta):
    #   m R^2 theta'' = m Omega^2 R^2 sin(theta) cos(theta) - m g R sin(theta)   (the frame turns with t)
    model = load_system(write(tmp_path, "bead_on_hoop", HOOP))
    m, R, g, Om, th = (sym(n) for n in ("m", "R", "g", "Omega", "theta"))
    eq = derive(model, ["lagrange_dalembert"]).primary
    assert simplified_zero(eq.mass_matrix[0, 0] - m * R ** 2)
    assert simplified_zero(eq.forcing[0] - (m * Om ** 2 * R ** 2 * sp.sin(th) * sp.cos(th) - m * g * R * sp.sin(th)))
    T = m / 2 * (R ** 2 * parse("dot(theta)") ** 2 + Om ** 2 * R ** 2 * sp.sin(th) ** 2)
    assert simplified_zero(model.kinetic - T)


# -- contact points of convex shapes -------------------------------------------------------------------
def _surface_point(kind, size, axis, s):
    """A point of the surface from two parameters (brute force: the height is minimised over them)."""
    u, v = s
    if kind == "sphere":
        R, = size
        return R * np.array([np.cos(u) * np.cos(v), np.sin(u) * np.cos(v), np.sin(v)])
    if kind == "ellipsoid":
        a, b, c = size
        return np.array([a * np.cos(u) * np.cos(v), b * np.sin(u) * np.cos(v), c * np.sin(v)])
    if kind == "paraboloid":
        a, b = size
        return np.array([u, v, u ** 2 / (2 * a) + v ** 2 / (2 * b)])
    if kind == "disc":
        R, = size
        e = np.asarray(axis, float)
        p = np.cross(e, [0.3, 0.5, 0.8])
        p /= np.linalg.norm(p)
        q = np.cross(e, p)
        return R * (np.cos(u) * p + np.sin(u) * q)
    raise KeyError(kind)


@pytest.mark.parametrize("kind, size, axis", [("sphere", (0.7,), None), ("ellipsoid", (0.2, 0.03, 0.02), None),
                                              ("paraboloid", (2.0, 0.045), None), ("disc", (0.35,), (0, 1, 0))])
def test_contact_point_is_the_lowest_point_of_the_surface(kind, size, axis):
    rng = np.random.default_rng(3)
    for _ in range(4):
        n = rng.normal(size=3)
        n[2] = abs(n[2]) + 0.5                     # the plane's normal towards the body (paraboloid: n3 > 0)
        n /= np.linalg.norm(n)
        formula = np.array([float(c) for c in contact_offset(kind, [sp.Float(c) for c in n], size, axis)])
        best = None
        for start in rng.uniform(-1, 1, size=(12, 2)):
            res = minimize(lambda s: float(n @ _surface_point(kind, size, axis, s)), start, method="Nelder-Mead",
                           options={"xatol": 1e-12, "fatol": 1e-15, "maxiter": 4000})
            if best is None or res.fun < best.fun:
                best = res
        brute = _surface_point(kind, size, axis, best.x)
        assert n @ formula == pytest.approx(best.fun, abs=1e-9)
        assert np.abs(brute - formula).max() < 1e-4 * max(size)


# -- named quantities ----------------------------------------------------------------------------------
def test_named_quantities_are_the_kinematics_written_by_hand():
    model = load_system("rolling_coin_bodies")
    q = model.quantities
    theta, psi = sym("theta"), sym("psi")
    # the disc's spin about its own axis, and the vertical in the tilt frame
    assert simplified_zero(q.value("w_disc_y") - (parse("dot(phi)") + parse("dot(psi)") * sp.sin(theta)))
    assert simplified_zero(q.value("e_N_z_tilt_z") - sp.cos(theta))
    assert simplified_zero(q.value("r_G_z") - sym("R") * sp.cos(theta))
    assert simplified_zero(q.value("v_G_x") - parse("dot(x)"))
    assert q.value("w_nowhere_x") is None and not q.is_name("e_disc_q_N_z")
    # a claim may use them
    from nhstudy.claims import check_model
    (rec,) = check_model(model, [{"name": "spin about the axis is conserved when upright", "identity": "w_disc_y",
                                  "equals": "dot(phi) + dot(psi)*sin(theta)"}])
    assert rec["verdict"] == "confirmed"


# -- the Whipple bicycle against Meijaard et al. 2007 -----------------------------------------------------
# Table 2 (transcribed in hazelnusse/OBD whipple/tests/whipple-eigs-unittest.cpp): weave pair, capsize, castor
TABLE2 = {
    0: [3.13164324790656, 5.53094371765393, -3.13164324790656, -5.53094371765393],
    3: [complex(1.70675605663975, 2.31582447384325), complex(1.70675605663975, -2.31582447384325),
        -2.63366137253667, -10.35101467245920],
    5: [complex(-0.77534188219585, 4.46486771378823), complex(-0.77534188219585, -4.46486771378823),
        -0.32286642900409, -14.07838969279820],
    8: [complex(-2.69348683581097, 8.46037971396931), complex(-2.69348683581097, -8.46037971396931),
        0.14327879765713, -20.27940894394569],
}


@pytest.fixture(scope="module")
def bicycle():
    entry = {"name": "upright", "symmetries": ["x_translation", "y_translation", "heading", "rear_spin", "front_spin"],
             "pin": {"x": 0, "y": 0, "yaw": 0, "rear": 0, "front": 0, "dot(yaw)": 0},
             "guess": {"roll": 0, "pitch": 0, "steer": 0, "dot(x)": 5, "dot(rear)": -5 / 0.3, "dot(front)": -5 / 0.35},
             "omega": {"x_translation": 5, "rear_spin": -5 / 0.3, "front_spin": -5 / 0.35},
             "family": {"name": "speed", "expr": "dot(x)", "values": {"from": 0, "to": 10, "num": 11}, "start": 5}}
    return family(load_system("whipple_bicycle"), entry)


@pytest.mark.parametrize("v", sorted(TABLE2))
def test_bicycle_eigenvalues_are_meijaards_table_2(bicycle, v):
    (point,) = [p for p in bicycle["points"] if p["family"] == v]
    tool = sorted((complex(*e) for e in point["eigenvalues"]), key=abs)
    assert abs(tool[0]) < 1e-10                  # the direction along the family (a change of speed)
    for want in TABLE2[v]:
        assert min(abs(want - z) for z in tool[1:]) < 1e-8, (v, want, tool)


def test_bicycle_weave_and_capsize_speeds(bicycle):
    # Table 2(a): v_w = 4.29238253634111, v_c = 6.02426201538837
    weave, capsize = bicycle["changes"]
    assert weave["to"] == "spectrally_stable" and capsize["to"] == "unstable"
    assert weave["at"] == pytest.approx(4.29238253634111, abs=1e-6)
    assert capsize["at"] == pytest.approx(6.02426201538837, abs=1e-6)
    assert abs(weave["eigenvalue"][1]) == pytest.approx(3.43503384866144, abs=1e-6)   # the weave frequency there


def test_a_rolling_hoop_changes_stability_at_sqrt_g_over_4R():
    # a thin hoop (I_d = m R^2/2, I_a = m R^2): Routh's threshold m g R I_d / (I_a (I_a + m R^2)) = g/(4R)
    model = load_system("rolling_coin_bodies", {"I_d": 0.5, "I_a": 1.0})
    entry = dict(UPRIGHT, family={"name": "spin_rate", "expr": "dot(phi)",
                                  "values": {"from": 1.5, "to": 1.6, "num": 3}, "start": 1.6},
                 guess={"theta": 0, "dot(phi)": 1.6, "dot(x)": 1.6}, omega={"spin": 1.6, "x_translation": 1.6})
    (change,) = family(model, entry)["changes"]
    assert change["at"] == pytest.approx(math.sqrt(9.81 / 4), abs=1e-8)
