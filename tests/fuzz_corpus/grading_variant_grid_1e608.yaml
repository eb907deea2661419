title: a variant grid of 1e+308 / 1e-300 values (was an OverflowError in grading/variants.py, exit 3)
system: knife_edge
variants:
  parameters: {m: {from: 0, to: 1.0e+308, step: 1.0e-300}}
questions:
  - {id: mass_matrix, points: 2, prompt: "Write $M(q)$.", check: {matrix: mass_matrix}}
