title: t
system: knife_edge
claims:
  - {name: [a], rate: dot(phi), equals: 0}
  - {name: b, rate: dot(phi), equals: 0, trace: [[a]]}
