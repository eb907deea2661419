name: osc
title: "before\0after"
coordinates: [x]
kinetic: dot(x)**2
