title: t
system: knife_edge
formulations: [[hamiltonian], lagrange_dalembert]
