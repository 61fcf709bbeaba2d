# Fig. 12 over the floor: stride length against the ground damping bg (N s/m), continued up
# from the published 1000 to 4000 and back down to 200 (30 s holds, dt = 1e-4, located events).
name: bifurcation_ground_damping
kind: sweep
mode: continuation
base:
  name: bg
  duration: 10.0
  dt: 1.0e-4
  walkers: [{name: a}]
  integration: {locate_events: true}
vary:
  - {path: walkers.0.params.bg, from: 1000.0, to: 4000.0, step: 200.0}
continuation: {hold: 30.0, settle: 10.0, down_to: 200.0}
