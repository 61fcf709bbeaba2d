# The walkers' Arnold tongue: locked or not, over leg-length mismatch (b's legs scaled) x
# coupling strength (pulse amplitude 1.5 and kx 6/m, both scaled). Coupling on at 5 s, figures
# over the last 15 s of 35. Both start with a 0.25 rad spread: from the standard 0.3 rad a
# walker with legs 6% or more longer falls on its own at ~2.2 s (0.3 rad is a longer first step
# for longer legs), before any coupling.
name: entrainment_map
kind: sweep
mode: independent
base:
  name: pair
  duration: 35.0
  walkers:
    - name: a
      start: {spread: 0.25}
    - name: b
      start: {x: -0.4, lead: right, spread: 0.25}
  coupling:
    start: 5.0
    pulse: {amplitude: 1.5, latency: 0.2, duration: 0.05}
    tonic: {kx: 6.0, ramp: 5.0}
  analysis: {start: 20.0}
vary:
  - path: [walkers.1.params.l1, walkers.1.params.l2]
    scale: [0.5, 0.6]
    label: leg_scale_b
    values: [1.0, 1.02, 1.04, 1.06, 1.08, 1.10, 1.12, 1.14, 1.16, 1.20]
  - path: [coupling.pulse.amplitude, coupling.tonic.kx]
    scale: [1.5, 6.0]
    label: coupling_strength
    values: [0.0, 0.1, 0.25, 0.5, 0.75, 1.0, 1.5]
