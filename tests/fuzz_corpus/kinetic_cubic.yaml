name: osc
parameters: {m: 1}
coordinates: [x]
kinetic: m*dot(x)**2 + dot(x)**3
