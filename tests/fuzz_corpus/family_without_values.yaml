title: t
system: knife_edge
equilibria:
  - name: straight
    symmetries: [x_translation, y_translation, plane_rotation]
    pin: {x: 0, y: 0, phi: 0, dot(phi): 0}
    family: {name: speed, expr: dot(x)}
    guess: {dot(x): 0.2}
