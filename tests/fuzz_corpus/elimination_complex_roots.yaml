# sympy returns three roots of y**3 + y + 1 for the real symbol y, two of them complex
name: elimination_complex_roots
coordinates: [x, y]
kinetic: (dot(x)**2 + dot(y)**2)/2
constraints:
  holonomic:
    - {name: h, expr: y**3 + y + 1, eliminate: y}
