title: Tractor with seven trailers — brackets of a ten-coordinate system, evaluated numerically
system: ../systems/n_trailer.yaml
# Ten coordinates, eight knife edges. Every entry of the metric K couples the tractor's position
# with the trailers' headings, so the symbolic bracket (K^-1 and (A K^-1 A^T)^-1 of trigonometric
# entries) is not formed; the bracket of seed 002 (2.35) is evaluated at states instead
# (nhstudy.numeric.bracket) and compared with Lagrange-d'Alembert as a formulation in its own right.
# The claims state what holds for any Lagrangian system, written out by hand for this one:
#   - the Legendre transform is canonical: [q^i, p_j] = -delta_ij and [p_i, p_j] = 0 (the thesis's
#     sign, [f1, f2] = <df2 | X_f1>), with the momenta p = dL/d dot(q) written from the bodies: the
#     total linear momentum (Px, Py), the tractor's heading momentum L0 and the last trailer's L7
#     (trailer 7 rotates about the axle of trailer 6, the tractor about its own axle);
#   - the non-holonomic bracket (2.35) of two functions of position vanishes, and so does the bracket
#     of any function with a constraint function (the constraint forms are in its kernel);
#   - and one claim that is false: that the tractor's heading bracket is that of a body turning
#     alone about its axle, -1/(J0 + m0 a^2), which forgets that K couples it with (x, y).
definitions:
  Px: m0*v_G0_x + m*(v_G1_x + v_G2_x + v_G3_x + v_G4_x + v_G5_x + v_G6_x + v_G7_x)
  Py: m0*v_G0_y + m*(v_G1_y + v_G2_y + v_G3_y + v_G4_y + v_G5_y + v_G6_y + v_G7_y)
  L0: m0*a*(-sin(th0)*v_G0_x + cos(th0)*v_G0_y) + J0*dot(th0)
  L7: m*d/2*(sin(th7)*v_G7_x - cos(th7)*v_G7_y) + J*dot(th7)
  c0: -sin(th0)*dot(x) + cos(th0)*dot(y)                # the tractor's knife edge (axle0)
  c3: -sin(th3)*v_P3_x + cos(th3)*v_P3_y                # trailer 3's knife edge (axle3)
simulations:
  - name: weaving
    initial: {x: 0, y: 0, th0: 0.3, th1: -0.2, th2: 0.25, th3: -0.15, th4: 0.2, th5: -0.1, th6: 0.15, th7: -0.05,
              dot(x): 1, dot(th0): 0.4}
    t_end: 10
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
    samples: 400
checks:
  energy_drift: 1.0e-8
  constraint_drift: 1.0e-8
  formulation_agreement: 1.0e-9
claims:
  # canonical relations of the Legendre transform: check the Poisson tensor, its q-u and u-u blocks
  - {name: "[x, Px] = -1", bracket: [x, Px], type: poisson, equals: -1}
  - {name: "[y, Py] = -1", bracket: [y, Py], type: poisson, equals: -1}
  - {name: "[th0, L0] = -1", bracket: [th0, L0], type: poisson, equals: -1}
  - {name: "[th7, L7] = -1", bracket: [th7, L7], type: poisson, equals: -1}
  - {name: "[x, Py] = 0", bracket: [x, Py], type: poisson, equals: 0}
  - {name: "[th3, L0] = 0", bracket: [th3, L0], type: poisson, equals: 0}
  - {name: "[Px, Py] = 0", bracket: [Px, Py], type: poisson, equals: 0}
  - {name: "[Px, L0] = 0", bracket: [Px, L0], type: poisson, equals: 0}
  - {name: "[L0, L7] = 0", bracket: [L0, L7], type: poisson, equals: 0}
  # the non-holonomic bracket (2.35)
  - {name: "{th2, th5} = 0", bracket: [th2, th5], equals: 0}
  - {name: "{x, th4} = 0", bracket: [x, th4], equals: 0}
  - {name: "{dot(th0), c3} = 0", bracket: [dot(th0), c3], equals: 0}
  - {name: "{dot(x), c0} = 0", bracket: [dot(x), c0], equals: 0}
  # false: the heading as if it turned alone about the axle
  - {name: "[th0, dot(th0)] = -1/(J0 + m0 a^2)", bracket: [th0, dot(th0)], type: poisson, equals: -1/(J0 + m0*a**2)}
