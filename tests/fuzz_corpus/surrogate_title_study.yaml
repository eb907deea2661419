title: "\ud800"
system: systems/tiny.yaml
formulations: [lagrange_dalembert]
simulations:
  - name: s
    initial: {x: 1, y: 0, dot(x): 0, dot(y): 1}
    t_end: 1
    samples: 10
report: {formats: [json, html]}
