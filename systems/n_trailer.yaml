name: n_trailer
title: Tractor with seven trailers on a plane (the N-trailer), ten coordinates
source: "J.-P. Laumond, Controllability of a multibody mobile robot, IEEE Trans. Robotics and Automation 9:755-763 (1993); O. J. Sordalen, Conversion of the kinematics of a car with n trailers into a chained form, ICRA 1993 (the kinematics); masses and inertias added here"
# A tractor (heading th0) pulls seven trailers (headings th1..th7), each hitched at the rear axle
# of the one in front of it (zero hitch offset: the standard N-trailer). Every axle is a knife
# edge: the midpoint of each axle has no velocity across its body. (x, y) is the tractor's axle.
# The tractor's mass centre is a ahead of its axle; each trailer's is midway along its length d.
# Ten coordinates, eight nonholonomic constraints, two degrees of freedom; no gravity (the plane
# is level) and no loads, so the energy T is conserved. The metric couples every coordinate, so
# the bracket is evaluated numerically (nhstudy.numeric.bracket): its symbolic inverse would be
# a 10 x 10 matrix of trigonometric entries.
parameters:
  m0: {value: 2, description: tractor mass, unit: kg}
  J0: {value: 0.5, description: tractor moment of inertia about its mass centre, unit: kg m^2}
  a: {value: 0.4, description: tractor mass centre ahead of its axle, unit: m}
  m: {value: 1, description: trailer mass, unit: kg}
  J: {value: 0.1, description: trailer moment of inertia about its mass centre, unit: kg m^2}
  d: {value: 1, description: trailer length (hitch to axle), unit: m}
coordinates: [x, y, th0, th1, th2, th3, th4, th5, th6, th7]
frames:
  tractor: {parent: N, rotate: {axis: z, angle: th0}}
  trailer1: {parent: N, rotate: {axis: z, angle: th1}}
  trailer2: {parent: N, rotate: {axis: z, angle: th2}}
  trailer3: {parent: N, rotate: {axis: z, angle: th3}}
  trailer4: {parent: N, rotate: {axis: z, angle: th4}}
  trailer5: {parent: N, rotate: {axis: z, angle: th5}}
  trailer6: {parent: N, rotate: {axis: z, angle: th6}}
  trailer7: {parent: N, rotate: {axis: z, angle: th7}}
points:
  P0: {position: [x, y, 0], frame: N}                 # the tractor's axle
  G0: {from: P0, position: [a, 0, 0], frame: tractor}
  P1: {from: P0, position: [-d, 0, 0], frame: trailer1}      # trailer 1's axle
  G1: {from: P1, position: [d/2, 0, 0], frame: trailer1}
  P2: {from: P1, position: [-d, 0, 0], frame: trailer2}      # trailer 2's axle
  G2: {from: P2, position: [d/2, 0, 0], frame: trailer2}
  P3: {from: P2, position: [-d, 0, 0], frame: trailer3}      # trailer 3's axle
  G3: {from: P3, position: [d/2, 0, 0], frame: trailer3}
  P4: {from: P3, position: [-d, 0, 0], frame: trailer4}      # trailer 4's axle
  G4: {from: P4, position: [d/2, 0, 0], frame: trailer4}
  P5: {from: P4, position: [-d, 0, 0], frame: trailer5}      # trailer 5's axle
  G5: {from: P5, position: [d/2, 0, 0], frame: trailer5}
  P6: {from: P5, position: [-d, 0, 0], frame: trailer6}      # trailer 6's axle
  G6: {from: P6, position: [d/2, 0, 0], frame: trailer6}
  P7: {from: P6, position: [-d, 0, 0], frame: trailer7}      # trailer 7's axle
  G7: {from: P7, position: [d/2, 0, 0], frame: trailer7}
bodies:
  tractor: {frame: tractor, mass_center: G0, mass: m0, inertia: {principal: [J0/2, J0/2, J0]}}
  trailer1: {frame: trailer1, mass_center: G1, mass: m, inertia: {principal: [J/2, J/2, J]}}
  trailer2: {frame: trailer2, mass_center: G2, mass: m, inertia: {principal: [J/2, J/2, J]}}
  trailer3: {frame: trailer3, mass_center: G3, mass: m, inertia: {principal: [J/2, J/2, J]}}
  trailer4: {frame: trailer4, mass_center: G4, mass: m, inertia: {principal: [J/2, J/2, J]}}
  trailer5: {frame: trailer5, mass_center: G5, mass: m, inertia: {principal: [J/2, J/2, J]}}
  trailer6: {frame: trailer6, mass_center: G6, mass: m, inertia: {principal: [J/2, J/2, J]}}
  trailer7: {frame: trailer7, mass_center: G7, mass: m, inertia: {principal: [J/2, J/2, J]}}
contacts:
  - {name: axle0, kind: knife_edge, body: tractor, point: P0, direction: [0, 1, 0]}
  - {name: axle1, kind: knife_edge, body: trailer1, point: P1, direction: [0, 1, 0]}
  - {name: axle2, kind: knife_edge, body: trailer2, point: P2, direction: [0, 1, 0]}
  - {name: axle3, kind: knife_edge, body: trailer3, point: P3, direction: [0, 1, 0]}
  - {name: axle4, kind: knife_edge, body: trailer4, point: P4, direction: [0, 1, 0]}
  - {name: axle5, kind: knife_edge, body: trailer5, point: P5, direction: [0, 1, 0]}
  - {name: axle6, kind: knife_edge, body: trailer6, point: P6, direction: [0, 1, 0]}
  - {name: axle7, kind: knife_edge, body: trailer7, point: P7, direction: [0, 1, 0]}
symmetries:
  - name: x_translation
    generator: {x: 1}
  - name: y_translation
    generator: {y: 1}
  - name: rotation
    generator: {x: -y, y: x, th0: 1, th1: 1, th2: 1, th3: 1, th4: 1, th5: 1, th6: 1, th7: 1}
