name: osc
parameters: {m: .nan, k: 1}
coordinates: [x]
kinetic: m/2*dot(x)**2
potential: k/2*x**2
