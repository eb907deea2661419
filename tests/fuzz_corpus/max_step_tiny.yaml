title: max_step_tiny.yaml
system: systems/tiny.yaml
formulations: [lagrange_dalembert]

simulations:
  - name: s
    initial: {x: 1, y: 0, dot(x): 0, dot(y): 1}
    t_end: 5
    max_step: 1.0e-300
report: {formats: [json]}
