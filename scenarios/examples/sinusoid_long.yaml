# Fig. 7: a sinusoidal floor whose wavelength (6 m) is long compared to the stride (1.48 m).
name: sinusoid_long
duration: 30.0
terrain: {type: sinusoid, amplitude: 0.05, wavelength: 6.0, start: 3.0}
walkers:
  - name: a
