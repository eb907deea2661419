title: inconsistent_rows_study.yaml
system: systems/inconsistent_rows.yaml
formulations: [lagrange_dalembert]
simulations:
  - name: s
    initial: {x: 0, y: 0}
    t_end: 1
    samples: 10
report: {formats: [json]}
