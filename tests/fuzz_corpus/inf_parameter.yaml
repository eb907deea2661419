name: osc
parameters: {m: 1, k: {value: .inf, unit: N/m}}
coordinates: [x]
kinetic: m/2*dot(x)**2
potential: k/2*x**2
