name: osc
parameters: {m: 1, a: 1, b: 2}
coordinates: [x, y, z]
kinetic: m/2*(dot(x)**2 + dot(y)**2 + dot(z)**2)
potential: (x + y + z + a + b)**64
