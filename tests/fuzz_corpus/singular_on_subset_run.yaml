title: singular_on_subset_run.yaml
system: systems/singular_on_subset.yaml
formulations: [lagrange_dalembert]
simulations:
  - name: s
    initial: {x: 0, e: 1, dot(e): 1}
    t_end: 1
    samples: 10
report: {formats: [json]}
