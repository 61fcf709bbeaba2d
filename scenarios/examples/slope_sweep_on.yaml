# Fig. 7: walkable slopes, starting on the slope (the lower ankle on the floor), for three start
# spreads: the standard 0.3 rad start is at the edge of the gait's basin, and on a slope it
# matters which start is used.
name: slope_sweep_on
kind: sweep
base:
  name: slope
  duration: 30.0
  terrain: {type: slope, grade: 0.0}
  walkers: [{name: a}]
  analysis: {start: 15.0}
vary:
  - {path: terrain.grade, from: -0.20, to: 0.12, step: 0.01}
  - {path: walkers.0.start.spread, values: [0.2, 0.25, 0.3]}
