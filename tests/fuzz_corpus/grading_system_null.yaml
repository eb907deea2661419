title: an assignment whose system key is empty (was an AttributeError in grading/shapes.py, exit 3)
system: null
questions:
  - {id: mass_matrix, points: 2, prompt: "Write $M(q)$.", check: {matrix: mass_matrix}}
