name: osc
parameters: {m: 1, m: 2}
coordinates: [x]
kinetic: m/2*dot(x)**2
kinetic: m*dot(x)**2
