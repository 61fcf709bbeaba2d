name: entrainment_map
kind: sweep
mode: independent
base:
  name: pair
  duration: 35.0
  walkers:
  - name: a
    start:
      spread: 0.25
  - name: b
    start:
      x: -0.4
      lead: right
      spread: 0.25
  coupling:
    start: 5.0
    pulse:
      amplitude: 1.5
      latency: 0.2
      duration: 0.05
    tonic:
      kx: 6.0
      ramp: 5.0
  analysis:
    start: 20.0
vary:
- path:
  - walkers.1.params.l1
  - walkers.1.params.l2
  scale:
  - 0.5
  - 0.6
  label: leg_scale_b
  values:
  - 1.0
  - 1.02
  - 1.04
  - 1.06
  - 1.08
  - 1.1
  - 1.12
  - 1.14
  - 1.16
  - 1.2
- path:
  - coupling.pulse.amplitude
  - coupling.tonic.kx
  scale:
  - 1.5
  - 6.0
  label: coupling_strength
  values:
  - 0.0
  - 0.1
  - 0.25
  - 0.5
  - 0.75
  - 1.0
  - 1.5
