# Fig. 6: a 200 N forward push for 0.2 s on the swing shank; the gait returns within a cycle.
name: push_swing_leg
duration: 20.0
walkers:
  - name: a
perturbations:
  - {walker: a, body: left_shank, force: [200.0, 0.0], start: 10.0, duration: 0.2}
integration: {locate_events: true}
analysis: {start: 14.0}
