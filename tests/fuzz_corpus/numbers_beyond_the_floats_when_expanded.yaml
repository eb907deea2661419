name: fuzzed
parameters: {m: 1, g: 9.81}
coordinates: [x, y]
kinetic: 'm/2*(dot(x)**2 + dot(y)**2)*(2 + sin(-(((x)+(1e308))**23)))'
potential: 'm*g*y'
constraints:
  nonholonomic:
    - {name: roll, expr: 'dot(x) - y*dot(y)'}
forces: {x: '0'}
