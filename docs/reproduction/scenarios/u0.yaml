name: u0_hysteresis
kind: sweep
mode: continuation
base:
  name: u0_base
  duration: 10.0
  walkers:
  - name: a
    u0: 5.5
vary:
- path: walkers.0.u0
  from: 5.5
  to: 8.2
  step: 0.1
continuation:
  hold: 10.0
  settle: 10.0
  down_to: 3.0
