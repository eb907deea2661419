# three real roots, each written by sympy through sqrt(-1)
name: elimination_casus_irreducibilis
coordinates: [x, y]
kinetic: (dot(x)**2 + dot(y)**2)/2
constraints:
  holonomic:
    - {name: h, expr: y**3 - 3*y + 1, eliminate: y}
