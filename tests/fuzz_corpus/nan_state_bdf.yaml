title: nan_state_bdf.yaml
system: systems/quartic.yaml
formulations: [lagrange_dalembert]

simulations:
  - name: s
    initial: {x: 1, dot(x): 0}
    t_end: 10
    method: BDF
report: {formats: [json]}
