# The Arnold tongue of one walker on a vertically oscillating treadmill: platform frequency
# around the free step frequency (1.784 Hz) x amplitude; the map shows the PLV of steps with
# the floor, a dot where the walker is 1:1 locked, a cross where it fell (at 2 cm and more
# near resonance). benchmarks/floor_studies.py tongue runs the finer study of
# docs/moving_floor.md (also around the stride frequency).
name: floor_tongue
kind: sweep
mode: independent
base:
  name: platform
  duration: 40.0
  floor:
    type: platform
    motion: {type: sine, amplitude: 0.01, frequency: 1.784, onset: 2.0, fade: 3.0}
  walkers:
    - name: walker
  analysis: {start: 15.0}
  output: {rerun: false, figures: false}
vary:
  - path: floor.motion.frequency
    values: [1.60, 1.68, 1.73, 1.76, 1.784, 1.80, 1.84, 1.89, 1.96]
  - path: floor.motion.amplitude
    values: [0.0025, 0.005, 0.01, 0.02]
