# Fig. 12: bifurcation diagram of stride length against the knee/ankle oscillators' tau,
# continued up from the walk (0.025 s) and back down; each value held 20 s at dt = 1e-4 with
# located events, every stride of the second half plotted (bifurcation_diagram.png).
name: bifurcation_tau_knee_ankle
kind: sweep
mode: continuation
base:
  name: tau
  duration: 10.0
  dt: 1.0e-4
  walkers: [{name: a}]
  integration: {locate_events: true}
vary:
  - {path: walkers.0.params.tau_knee_ankle, from: 0.026, to: 0.068, step: 0.002}
continuation: {hold: 20.0, settle: 10.0, down_to: 0.026}
