title: tiny
system: knife_edge
formulations:
- lagrange_dalembert
simulations:
- name: zzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzz
  initial:
    x: 0
    y: 0
    phi: 0
    dot(x): 1
    dot(phi): 1
  t_end: 1
  samples: 20
checks:
  energy_drift: 1.0e-06
  constraint_drift: 1.0e-06
report:
  formats:
  - json
