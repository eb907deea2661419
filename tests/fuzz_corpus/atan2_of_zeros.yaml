name: fuzzed
parameters: {m: 1, g: 9.81}
coordinates: [x, y]
kinetic: 'm/2*(dot(x)**2 + dot(y)**2)*(2 + sin(-((atan2(0, 0))**-41)))'
potential: 'm*g*y'
constraints:
  nonholonomic:
    - {name: roll, expr: 'dot(x) - (-((atan2(0, -1.5496655088313685e-117))**-41))*dot(y)'}
forces: {x: '0'}
