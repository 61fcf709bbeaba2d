# Fig. 12 over the floor: stride length against the ground stiffness kg (N/m), continued up
# from the published 10 kN/m to 40 kN/m and back down to 2 kN/m (30 s holds, dt = 1e-4,
# located events).
name: bifurcation_ground_stiffness
kind: sweep
mode: continuation
base:
  name: kg
  duration: 10.0
  dt: 1.0e-4
  walkers: [{name: a}]
  integration: {locate_events: true}
vary:
  - {path: walkers.0.params.kg, from: 10000.0, to: 40000.0, step: 2000.0}
continuation: {hold: 30.0, settle: 10.0, down_to: 2000.0}
