title: singular_on_subset_initial.yaml
system: systems/singular_on_subset.yaml
formulations: [lagrange_dalembert]
simulations:
  - name: s
    initial: {x: 0, e: 0, dot(e): 1}
    t_end: 1
    samples: 10
report: {formats: [json]}
