name: side_by_side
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
coupling:
  start: 10.0
  pulse:
    amplitude: 1.5
    latency: 0.2
    duration: 0.05
    shape: rect
    locking: in_phase
  tonic:
    kx: 6.0
    kv: 0.0
    ramp: 5.0
    u0_min: 4.5
    u0_max: 7.5
    target: hip
  topology: mutual
analysis:
  start: 25.0
