name: osc
parameters: {m: 1, k: 1}
coordinates: [x]
kinetic: m/2*dot(x)**2
potential: sqrt(k - 2)*x**2
