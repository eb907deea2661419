title: sweep_time_limit_1e308.yaml
system: systems/pole.yaml
formulations: [lagrange_dalembert]
simulations:
  - name: s
    initial: {x: 1, dot(x): 0}
    t_end: 1
sweeps:
  - name: mc
    simulation: s
    samples: 4
    vary: {x: {uniform: [1, 2]}}
    record: {xf: "final(x)"}
    time_limit: 1.0e+308
report: {formats: [json]}
