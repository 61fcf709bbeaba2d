# A window on flat ground (bifurcation_tau_knee_ankle.yaml shows it as a spread at 0.034-0.036):
# knee/ankle tau raised from the walk to 0.035 s. The stride length wanders between 1.479 and
# 1.507 m without repeating; the touchdown multipliers include a real one at -1.27 and the
# exponent is +0.16/s — classified chaotic, a candidate (the walker's exponent reads high, see
# README). At 0.034 s the gait locks onto a period-11 cycle (at dt = 1e-4).
name: chaos_knee_tau_window
duration: 100.0
dt: 1.0e-4
walkers:
  - name: a
schedule:
  - {walker: a, time: 10.0, set: {tau_knee_ankle: 0.035}, ramp: 20.0}
integration: {locate_events: true}
analysis: {start: 40.0, dynamics: true}
output: {log_rate: 50}
