name: quartic
parameters: {m: 1}
coordinates: [x]
kinetic: m/2*dot(x)**2
potential: -x**4
