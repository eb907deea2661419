title: Rattleback — how often the spin reverses over a cloud of initial spins (Monte Carlo)
system: ../systems/rattleback.yaml
# Kane & Levinson's rattleback started from rest attitudes tilted by a few tenths of a degree and spun
# about its vertical axis at rates drawn uniformly from -8 to 8 rad/s: the fraction of runs whose spin
# w_body_z changes sign within 15 s, with its 95 % interval, and the time of the first reversal.
# Samples are drawn from the study's seed: each sample's draw depends on its index only, so the result
# is the same however the work is split between workers.
formulations: [lagrange_dalembert]
simulations:
  - name: spin
    initial: {x: 0, y: 0, gamma: 0, alpha: 0.008726646259971648, beta: 0.008726646259971648,
              dot(gamma): -5.0, dot(alpha): 0, dot(beta): 0}
    t_end: 15
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
    samples: 1501
  # The same start on a grid of spins instead of a cloud: 9 spins from -6 to 6 rad/s, one batched
  # integration. Every negative spin reverses within 10 s; the positive ones slow down, and the one
  # started without spin begins to turn (its rocking becomes spin): dot(gamma) of every member.
  - name: spin_grid
    initial: {x: 0, y: 0, gamma: 0, alpha: 0.008726646259971648, beta: 0.008726646259971648,
              dot(gamma): {from: -6, to: 6, num: 9}, dot(alpha): 0, dot(beta): 0}
    t_end: 10
    method: DOP853
    rtol: 1.0e-10
    atol: 1.0e-12
    samples: 201
sweeps:
  - name: reversals
    simulation: spin
    samples: 60
    vary: {dot(gamma): {uniform: [-8, 8]}, alpha: {normal: [0, 0.01]}, beta: {normal: [0, 0.01]}}
    record:
      reversed: "final(w_body_z) * initial(w_body_z) < 0"
      ever_reversed: "first_zero(w_body_z) > 0"
      t_first: "first_zero(w_body_z)"
checks:
  energy_drift: 1.0e-9
  constraint_drift: 1.0e-9
report:
  formats: [html, pdf, json]
