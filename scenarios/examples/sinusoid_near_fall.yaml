# A weakly chaotic gait, where the prototype saw a candidate: just below the amplitude at which
# the walker falls on a 4 m sinusoidal floor (continued up in bifurcation_sinusoid_amplitude.yaml:
# survives 5.25 cm, falls at 5.5 cm). Stride lengths 0.94-1.84 m, no period. The exponent over
# 1000 strides is +0.05 to +0.09/s from three states on the attractor, the same at d0 1e-6 and
# 1e-4 and at dt 1e-4 and 5e-5; the 2 cm floor (sinusoid_quasiperiodic.yaml) gives +0.0003/s.
name: sinusoid_near_fall
duration: 100.0
dt: 1.0e-4
terrain: {type: sinusoid, amplitude: 0.0525, wavelength: 4.0, start: 3.0}
walkers:
  - name: a
integration: {locate_events: true}
analysis: {start: 40.0, dynamics: true}
output: {log_rate: 50}
