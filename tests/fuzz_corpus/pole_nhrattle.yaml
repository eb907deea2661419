title: pole_nhrattle.yaml
system: systems/pole.yaml
formulations: [lagrange_dalembert]
simulations:
  - name: s
    initial: {x: 1, dot(x): 0}
    t_end: 5
    method: nhrattle
    step: 0.001
    samples: 200
report: {formats: [json]}
