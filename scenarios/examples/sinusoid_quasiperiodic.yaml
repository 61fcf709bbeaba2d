# Paper §6-5 / Fig. 12: a quasi-periodic gait on a sinusoidal floor (amplitude 2 cm,
# wavelength 4 m, 2.7 strides). The floor phase at each touchdown rotates incommensurately,
# and the stride length (1.31-1.63 m) follows it on a smooth curve (return_map_a.png, third
# panel) without ever repeating; the Lyapunov exponent is ~0.
name: sinusoid_quasiperiodic
duration: 100.0
dt: 1.0e-4
terrain: {type: sinusoid, amplitude: 0.02, wavelength: 4.0, start: 3.0}
walkers:
  - name: a
integration: {locate_events: true}
analysis: {start: 40.0, dynamics: true}
output: {log_rate: 50}
