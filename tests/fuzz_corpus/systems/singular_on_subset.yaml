# M = [[1, 0], [0, 0]] is singular everywhere, but the saddle-point matrix with A = [1, -e] is
# regular where e != 0 (ker A = span(e, 1), M on it = e**2): accepted; singular on e = 0.
name: singular_on_subset
coordinates: [x, e]
kinetic: dot(x)**2/2
constraints:
  nonholonomic:
    - {name: c, expr: dot(x) - e*dot(e)}
