name: osc
parameters: {m: 1}
coordinates: [x]
kinetic: m/2*dot(x)**2
potential: x*exp(exp(exp(exp(10))))
