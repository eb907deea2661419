name: pole
parameters: {k: 1}
coordinates: [x]
kinetic: dot(x)**2/2
potential: -k/x
