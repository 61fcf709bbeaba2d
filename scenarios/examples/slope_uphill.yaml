# Fig. 7: from flat ground onto a 5% uphill slope at x = 5 m.
name: slope_uphill
duration: 30.0
terrain: {type: slope, grade: 0.05, start: 5.0}
walkers:
  - name: a
analysis: {start: 15.0}
