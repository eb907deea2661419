name: osc
parameters: {m: 1}
coordinates: [x]
kinetic: 0
