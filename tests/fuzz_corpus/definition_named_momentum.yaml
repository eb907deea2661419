title: a definition that would be read as a momentum
system: knife_edge
definitions: {p_x: dot(x)}
claims:
  - {name: H, matrix: hamiltonian, equals: p_x**2/2}
