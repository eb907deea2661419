name: surrogate_title
title: "\ud800"
coordinates: [x]
kinetic: dot(x)**2/2
