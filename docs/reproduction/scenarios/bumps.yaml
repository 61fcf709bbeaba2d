name: bumps_sweep
kind: sweep
base:
  name: rough
  duration: 40.0
  terrain:
    type: bumps
    height: 0.01
    width: 0.5
    start: 3.0
  walkers:
  - name: a
  analysis:
    start: 20.0
vary:
- path: terrain.height
  values:
  - 0.0
  - 0.005
  - 0.01
  - 0.02
  - 0.03
  - 0.04
  - 0.06
- path: terrain.width
  values:
  - 0.25
  - 0.5
  - 1.0
- path: terrain.seed
  values:
  - 1
  - 2
  - 3
  - 4
  - 5
