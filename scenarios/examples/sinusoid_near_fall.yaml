# Looking for chaos where the prototype saw a candidate: just below the amplitude at which the
# walker falls on a 4 m sinusoidal floor (continued up in bifurcation_sinusoid_amplitude.yaml:
# survives 5.25 cm, falls at 5.5 cm). Stride lengths 0.94-1.84 m, no period; the exponent over
# 200 strides is +0.024/s at dt 1e-4 and +0.027/s at 5e-5 (d0 1e-6 and 1e-4 alike), falling as
# the estimate lengthens (+0.06 at 50 strides): ~0, quasi-periodic, not chaotic.
name: sinusoid_near_fall
duration: 100.0
dt: 1.0e-4
terrain: {type: sinusoid, amplitude: 0.0525, wavelength: 4.0, start: 3.0}
walkers:
  - name: a
integration: {locate_events: true}
analysis: {start: 40.0, dynamics: true}
output: {log_rate: 50}
