name: osc
parameters: {m: 1, lambda_roll: 2}
coordinates: [x, y]
kinetic: m/2*(dot(x)**2 + dot(y)**2)
potential: lambda_roll*x
constraints:
  nonholonomic:
    - {name: roll, expr: dot(x) - y*dot(y)}
