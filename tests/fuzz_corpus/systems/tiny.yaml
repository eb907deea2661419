name: tiny
parameters: {m: 1, k: 1}
coordinates: [x, y]
kinetic: m/2*(dot(x)**2 + dot(y)**2)
potential: k/2*(x**2 + y**2)
