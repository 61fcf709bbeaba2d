# Fig. 6 across the stride: 200 N forward on the swing shank for 0.2 s, started at eight onset
# phases of the stride that begins with the first right touchdown after 10 s (phase 0 = right
# touchdown). Rows: survived or fell, steps to recover (every later step within 5% of the
# steady step length and time), recovery time.
name: push_phases_swing
kind: sweep
base:
  name: push
  duration: 25.0
  walkers: [{name: a}]
  perturbations:
    - {walker: a, body: swing_shank, force: [200.0, 0.0], start: 10.0, duration: 0.2}
  integration: {locate_events: true}
vary:
  - path: perturbations.0.start
    label: onset_phase
    stride_phase: {walker: 0, after: 10.0}
    values: [0.0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875]
