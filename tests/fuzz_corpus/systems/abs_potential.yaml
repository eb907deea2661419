name: abs_potential
parameters: {m: 1, k: 1}
coordinates: [x]
kinetic: m/2*dot(x)**2
potential: k*Abs(x)
