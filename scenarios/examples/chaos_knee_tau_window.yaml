# A window on flat ground (bifurcation_tau_knee_ankle.yaml shows it as a spread at 0.034-0.036):
# knee/ankle tau raised from the walk to 0.035 s. The stride length wanders between 1.479 and
# 1.507 m without repeating over 200 strides, exponent -0.002/s over 1000 strides (~0):
# quasi-periodic. At 0.034 s it is close to an 11-stride resonance: the stride sequence almost
# repeats every 11 strides but slides by ~1.5 mm per cycle, steadily (not a locked cycle).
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
