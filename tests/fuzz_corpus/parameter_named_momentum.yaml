name: osc
parameters: {m: 1, p_x: 2}
coordinates: [x]
kinetic: m/2*dot(x)**2 + p_x*x*dot(x)
