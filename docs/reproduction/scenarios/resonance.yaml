name: bifurcation_resonance
kind: sweep
mode: continuation
base:
  name: resonance
  duration: 10.0
  dt: 0.0001
  terrain:
    type: sinusoid
    amplitude: 0.04
    wavelength: 4.45
    start: 3.0
  walkers:
  - name: a
  integration:
    locate_events: true
vary:
- path: terrain.wavelength
  from: 4.45
  to: 4.05
  step: -0.01
continuation:
  hold: 60.0
  settle: 30.0
