title: redundant_constraints.yaml
system: systems/redundant.yaml
formulations: [lagrange_dalembert]

simulations:
  - name: s
    initial: {x: 0, y: 0, dot(x): 1}
    t_end: 5
    samples: 50
report: {formats: [json]}
