title: abs_potential_run.yaml
system: systems/abs_potential.yaml
formulations: [lagrange_dalembert]

simulations:
  - name: s
    initial: {x: 1, dot(x): 0}
    t_end: 5
    samples: 50
report: {formats: [json]}
