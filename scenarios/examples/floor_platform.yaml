# One walker on a vertically oscillating treadmill: the whole floor moves by 1 cm at 1.80 Hz,
# 1% above the walker's free step frequency (1.784 Hz), fading in over 3 s from t = 2 s. The
# walker locks 1:1 with its steps (summary: floor.walkers.walker.steps.locked, PLV ~1), its
# stride period becomes two platform periods and its stride grows from 1.48 to ~1.55 m.
name: floor_platform
duration: 40.0
floor:
  type: platform
  motion: {type: sine, amplitude: 0.01, frequency: 1.80, onset: 2.0, fade: 3.0}
walkers:
  - name: walker
analysis: {start: 15.0}
output: {log_rate: 50}
