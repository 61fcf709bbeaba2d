name: flat_walk
description: One walker, published parameters, 30 s on flat ground.
duration: 30.0
walkers:
- name: a
  u0: 5.5
  start:
    x: 0.0
    lead: right
    spread: 0.3
output:
  rerun: true
  log_rate: 100
integration:
  locate_events: true
