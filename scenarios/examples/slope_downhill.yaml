# Fig. 7: from flat ground onto a 10% downhill slope at x = 5 m.
name: slope_downhill
duration: 30.0
terrain: {type: slope, grade: -0.10, start: 5.0}
walkers:
  - name: a
analysis: {start: 15.0}
