name: pair_uncoupled
duration: 40.0
walkers:
- name: a
- name: b
  params:
    l1: 0.52
    l2: 0.624
  start:
    x: -0.4
    lead: right
coupling: null
analysis:
  start: 25.0
output:
  rerun: false
