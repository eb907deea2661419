title: equilibria that are a number, with a stability question (was a TypeError in grading/assignment.py, exit 3)
system: rolling_coin
equilibria: 1
questions:
  - {id: threshold, points: 3, prompt: "Above which spin rate is it stable?",
     check: {stability: upright, stable: above, tol: 0.05}}
