name: redundant
parameters: {m: 1}
coordinates: [x, y]
kinetic: m/2*(dot(x)**2 + dot(y)**2)
constraints:
  nonholonomic:
    - {name: c1, expr: dot(x) - dot(y)}
    - {name: c2, expr: 2*dot(x) - 2*dot(y)}
