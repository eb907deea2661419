name: stiff
parameters: {m: 1, k: 1.0e+12}
coordinates: [x]
kinetic: m/2*dot(x)**2
potential: k/2*x**2
