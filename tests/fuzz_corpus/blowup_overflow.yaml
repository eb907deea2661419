title: blowup_overflow.yaml
system: systems/quartic.yaml
formulations: [lagrange_dalembert]

simulations:
  - name: s
    initial: {x: 1, dot(x): 0}
    t_end: 10
    samples: 50
report: {formats: [json]}
