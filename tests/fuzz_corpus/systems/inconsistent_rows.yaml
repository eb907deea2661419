name: inconsistent_rows
coordinates: [x, y]
kinetic: (dot(x)**2 + dot(y)**2)/2
constraints:
  nonholonomic:
    - {name: c1, expr: dot(x) - 1}
    - {name: c2, expr: dot(x) - 2}
