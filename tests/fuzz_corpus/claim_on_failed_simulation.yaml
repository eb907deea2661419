title: claim_on_failed_simulation.yaml
system: systems/pole.yaml
formulations: [lagrange_dalembert]
simulations:
  - name: s
    initial: {x: 1, dot(x): 0}
    t_end: 5
    method: DOP853
    samples: 200
claims:
  - {name: final x, trajectory: s, final: x, equals: 0, tol: 10, must_hold: true}
report: {formats: [json]}
