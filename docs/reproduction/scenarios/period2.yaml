name: chaos_period2
duration: 100.0
dt: 0.0001
walkers:
- name: a
schedule:
- walker: a
  time: 10.0
  set:
    tau_knee_ankle: 0.062
  ramp: 20.0
integration:
  locate_events: true
analysis:
  start: 40.0
  dynamics: true
output:
  log_rate: 50
  rerun: false
