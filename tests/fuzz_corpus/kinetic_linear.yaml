name: osc
parameters: {m: 1}
coordinates: [x]
kinetic: m*dot(x)
