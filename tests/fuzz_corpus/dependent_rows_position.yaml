name: dependent_rows_position
coordinates: [x, y]
kinetic: (dot(x)**2 + dot(y)**2)/2
constraints:
  nonholonomic:
    - {name: c1, expr: dot(x) - y*dot(y)}
    - {name: c2, expr: 2*dot(x) - 2*y*dot(y)}
