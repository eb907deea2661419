name: osc
parameters: {m: 1}
coordinates: [x]
kinetic: m/2*dot(x)**2
potential: sqrt(-1)*x**2
