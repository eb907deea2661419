title: velocity_without_inertia_run.yaml
system: systems/velocity_without_inertia.yaml
formulations: [lagrange_dalembert]
simulations:
  - name: s
    initial: {x: 1, y: 0, dot(x): 0}
    t_end: 1
    samples: 10
report: {formats: [json]}
