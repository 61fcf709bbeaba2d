name: running_8_3
description: One walker, published parameters, 30 s on flat ground.
duration: 10.0
walkers:
- name: a
  u0: 8.3
  start:
    x: 0.0
    lead: right
    spread: 0.3
output:
  rerun: false
  log_rate: 100
