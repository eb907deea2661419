title: Slider with a rotating link — energy balance under constant and time-varying F and T
system: ../systems/cart_pendulum.yaml
# The work W of F + F_amp*sin(w_F*t) on x1 and T + T_amp*cos(w_T*t) on theta2 is integrated with
# the motion; the check is E(t) - E(0) - W(t) = 0 (the holonomic constraints are eliminated and do
# not depend on time, so this balance is exact).
parameters: {F: 0.5, F_amp: 0.3, w_F: 2.0, T: 0.1, T_amp: 0.05, w_T: 3.0}
# All four formulations, the bracket included (it is the Poisson bracket here, with the forces
# projected), so that their agreement under F and T is checked.
formulations: [lagrange_dalembert, hamiltonian, manipulator, bracket]
simulations:
  - name: free
    parameters: {F: 0, F_amp: 0, T: 0, T_amp: 0}
    initial: {x1: 0, theta2: 1.0, dot(x1): 0, dot(theta2): 0}
    t_end: 20
    method: DOP853
    rtol: 1.0e-11
    atol: 1.0e-12
    samples: 1000
  - name: constant_forcing
    parameters: {F_amp: 0, T_amp: 0}
    initial: {x1: 0, theta2: 0.5, dot(x1): 0, dot(theta2): 0}
    t_end: 20
    method: DOP853
    rtol: 1.0e-11
    atol: 1.0e-12
    samples: 1000
  - name: oscillating_forcing
    initial: {x1: 0, theta2: 0.5, dot(x1): 0, dot(theta2): 0}
    t_end: 20
    method: DOP853
    rtol: 1.0e-11
    atol: 1.0e-12
    samples: 1000
  - name: oscillating_radau
    initial: {x1: 0, theta2: 0.5, dot(x1): 0, dot(theta2): 0}
    t_end: 20
    method: Radau
    rtol: 1.0e-10
    atol: 1.0e-12
    samples: 500
checks:
  energy_drift: 1.0e-8
  constraint_drift: 1.0e-9
  formulation_agreement: 1.0e-9
report:
  formats: [html, pdf, json]

# -- Claims: seed 000, section IV ----------------------------------------------------------------
# (32)-(35) and (44)-(47) are about all six coordinates with the four constraints (21)-(24) kept
# with multipliers (keep_holonomic: true); lambda_1..lambda_4 are named after the constraints,
# lambda_f1_slider_height ... lambda_f4_hinge_y. The paper's force and torque are constant:
# F_amp = T_amp = 0 (assume). Exponents such as F^{2-k} and T^{k-1} are read as (2-k) F and
# (k-1) T, as (32) defines them.
claims:
  - {name: "(32) generalized forces", source: "(32)", matrix: forces, keep_holonomic: true,
     assume: {F_amp: 0, T_amp: 0},
     note: "Q_y_k = m_k g counts gravity a second time: it is already in the potential (28)",
     equals: {x1: F, y1: m1*g, theta1: 0, x2: 0, y2: m2*g, theta2: T}}
  - name: "(33), (34)"
    source: "(33), (34)"
    matrix: equations_of_motion
    keep_holonomic: true
    assume: {F_amp: 0, T_amp: 0}
    note: "(33) reads m_k x_k'' = (-1)^k lambda_k + (2-k) F; its y part is garbled ('m_k y_k' = -m_k g + lambda_k z') and read as lambda_{k^2} like (46)"
    equals:
      x1: -lambda_f1_slider_height + F
      x2: lambda_f2_slider_angle
      y1: -m1*g + lambda_f1_slider_height
      y2: -m2*g + lambda_f4_hinge_y
      theta1: lambda_f2_slider_angle
      theta2: -b*(lambda_f3_hinge_x*cos(theta2) + lambda_f4_hinge_y*sin(theta2)) + T
    reading:
      - repair: "lambda_k -> lambda_3 in m_k x_k'' = (-1)^k lambda_k + (2-k) F, as (45) has it"
        equals: {x1: -lambda_f3_hinge_x + F, x2: lambda_f3_hinge_x}
  - {name: "(35) multipliers", source: "(35)", matrix: multipliers, keep_holonomic: true,
     assume: {F_amp: 0, T_amp: 0}, equals: {f1_slider_height: m1*g, f2_slider_angle: 0}}
  - {name: "(39) mass matrix", source: "(39)", matrix: mass_matrix, must_hold: true,
     equals: [[m1 + m2, m2*b*cos(theta2)], [m2*b*cos(theta2), I2 + m2*b**2]]}
  - {name: "(40) Coriolis matrix", source: "(40)", matrix: coriolis, must_hold: true,
     equals: [[0, -m2*b*dot(theta2)*sin(theta2)], [0, 0]]}
  - {name: "(41) gravity", source: "(41)", matrix: gravity, must_hold: true, equals: [0, m2*g*b*sin(theta2)]}
  - {name: "(41) inputs", source: "(41)", matrix: inputs, must_hold: true, assume: {F_amp: 0, T_amp: 0},
     equals: [F, T]}
  - name: "(44)-(47) Hamilton's equations"
    source: "(44)-(47)"
    matrix: hamilton_equations
    keep_holonomic: true
    assume: {F_amp: 0, T_amp: 0}
    note: "(45) and (47) are -dH_s/dq of (43) only; the forces F and T of (32) are not in them"
    equals:
      dot(x1): p_x1/m1
      dot(x2): p_x2/m2
      dot(y1): p_y1/m1
      dot(y2): p_y2/m2
      dot(theta1): p_theta1/I1
      dot(theta2): p_theta2/I2
      dot(p_x1): -lambda_f3_hinge_x
      dot(p_x2): lambda_f3_hinge_x
      dot(p_y1): -m1*g + lambda_f1_slider_height
      dot(p_y2): -m2*g + lambda_f4_hinge_y
      dot(p_theta1): lambda_f2_slider_angle
      dot(p_theta2): -b*(lambda_f3_hinge_x*cos(theta2) + lambda_f4_hinge_y*sin(theta2))
