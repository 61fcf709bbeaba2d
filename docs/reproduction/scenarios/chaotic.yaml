name: sinusoid_chaotic
duration: 100.0
dt: 0.0001
terrain:
  type: sinusoid
  amplitude: 0.04
  wavelength: 4.25
  start: 3.0
walkers:
- name: a
integration:
  locate_events: true
analysis:
  start: 40.0
  dynamics: true
output:
  log_rate: 50
  rerun: false
