# Fig. 12: bifurcation diagram of stride length against the knee/ankle oscillators' tau'
# (adaptation), continued up from the walk (0.30 s) and back down.
name: bifurcation_tau_prime_knee_ankle
kind: sweep
mode: continuation
base:
  name: tau_prime
  duration: 10.0
  dt: 1.0e-4
  walkers: [{name: a}]
  integration: {locate_events: true}
vary:
  - {path: walkers.0.params.tau_prime_knee_ankle, from: 0.31, to: 0.52, step: 0.01}
continuation: {hold: 20.0, settle: 10.0, down_to: 0.31}
