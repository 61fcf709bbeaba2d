# A window on flat ground (bifurcation_tau_knee_ankle.yaml shows it as a spread at 0.034-0.036):
# knee/ankle tau raised from the walk to 0.035 s. The stride length wanders between 1.479 and
# 1.507 m without repeating over 200 strides, exponent -0.03/s (~0): quasi-periodic. At
# 0.034 s the gait locks onto a period-11 cycle (the 11-stride map's leading multiplier 0.88,
# real: a stable, weakly attracting cycle inside the torus window).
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
