title: out_dot.yaml
system: systems/tiny.yaml
formulations: [lagrange_dalembert]

simulations:
  - name: s
    initial: {x: 1, y: 0, dot(x): 0, dot(y): 1}
    t_end: 5
    samples: 50
report: {formats: [json]}
