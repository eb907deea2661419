title: stiff_integration.yaml
system: systems/stiff.yaml
formulations: [lagrange_dalembert]

simulations:
  - name: s
    initial: {x: 1, dot(x): 0}
    t_end: 100
    method: RK45
report: {formats: [json]}
