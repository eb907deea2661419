name: osc
parameters: {m: 1}
coordinates: [x, y]
kinetic: m/2*dot(x)**2
potential: y**2
