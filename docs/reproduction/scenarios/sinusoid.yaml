name: sinusoid_map
kind: sweep
base:
  name: waves
  duration: 40.0
  terrain:
    type: sinusoid
    amplitude: 0.02
    wavelength: 3.0
    start: 3.0
  walkers:
  - name: a
  analysis:
    start: 20.0
vary:
- path: terrain.wavelength
  values:
  - 0.5
  - 0.75
  - 1.0
  - 1.25
  - 1.4
  - 1.48
  - 1.6
  - 2.0
  - 2.96
  - 4.0
  - 6.0
  - 10.0
- path: terrain.amplitude
  values:
  - 0.005
  - 0.01
  - 0.02
  - 0.03
  - 0.05
  - 0.08
