# Fig. 7: walkable slopes, entering each from flat ground at x = 5 m. The paper: -15% to +10%.
name: slope_sweep_enter
kind: sweep
base:
  name: slope
  duration: 30.0
  terrain: {type: slope, grade: 0.0, start: 5.0}
  walkers: [{name: a}]
  analysis: {start: 15.0}
vary:
  - {path: terrain.grade, from: -0.30, to: 0.20, step: 0.01}
