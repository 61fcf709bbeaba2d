name: running
duration: 40.0
walkers:
- name: a
schedule:
- walker: a
  time: 5.0
  set:
    u0: 8.0
  ramp: 10.0
analysis:
  start: 25.0
output:
  rerun: false
