# Paper §6-5 / Fig. 12: a period-3 gait on a sinusoidal floor whose wavelength is three
# strides (4.45 m, amplitude 1 cm): three strides per wave, the same three stride lengths
# (1.425-1.549 m) for 400 strides. The lock is weak: the 3-stride map's leading multiplier,
# the floor-phase direction, is 0.9995-1.0002 (4.44-4.46 m), the exponent -0.01 to -0.02/s.
# At 4.40 and 4.48 m the gait is quasi-periodic again (bifurcation_sinusoid_wavelength.yaml).
name: chaos_period3_sinusoid
duration: 100.0
dt: 1.0e-4
terrain: {type: sinusoid, amplitude: 0.01, wavelength: 4.45, start: 3.0}
walkers:
  - name: a
integration: {locate_events: true}
analysis: {start: 40.0, dynamics: true}
output: {log_rate: 50}
