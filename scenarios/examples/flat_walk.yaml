# The standard walk of the paper (§6-1): u0 = 5.5 on flat ground, from rest.
name: flat_walk
description: One walker, published parameters, 30 s on flat ground.
duration: 30.0
walkers:
  - name: a
    u0: 5.5
    start: {x: 0.0, lead: right, spread: 0.3}
output: {rerun: true, log_rate: 100}
