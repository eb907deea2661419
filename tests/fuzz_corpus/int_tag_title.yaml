name: osc
title: !!int abc
coordinates: [x]
kinetic: dot(x)**2
