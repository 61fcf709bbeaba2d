name: push_trunk
duration: 20.0
walkers:
- name: a
perturbations:
- walker: a
  body: trunk
  force:
  - 288.0
  - 0.0
  start: 10.0
  duration: 0.2
integration:
  locate_events: true
analysis:
  start: 15.0
output:
  rerun: false
