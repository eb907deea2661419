name: inertia_huge_second
parameters: {m: 1, r: 1, g: 9.81, A: 1.0e+308}
coordinates: [x, y, psi, theta, phi]     # heading, tilt, spin
frames:                                  # N, the inertial frame, is given
  A: {parent: N, rotate: {axis: z, angle: psi}}
  B: {parent: A, rotate: {axis: x, angle: theta}}
  C: {parent: B, rotate: {axis: y, angle: phi}}
points:
  P: {position: [x, y, 0], frame: N}             # the contact point
  G: {from: P, position: [0, 0, r], frame: B}    # the centre
bodies:
  coin: {frame: C, mass_center: G, mass: m, inertia: {principal: [1, A, 1], frame: C}}
gravity: {vector: [0, 0, -g], frame: N}
contacts:
  - {kind: rolling, body: coin, point: P, surface: {plane: z}}
