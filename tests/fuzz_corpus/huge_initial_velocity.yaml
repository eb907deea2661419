title: huge_initial_velocity.yaml
system: systems/quartic.yaml
formulations: [lagrange_dalembert]

simulations:
  - name: s
    initial: {x: 0, dot(x): 1.0e+200}
    t_end: 5
    samples: 50
report: {formats: [json]}
