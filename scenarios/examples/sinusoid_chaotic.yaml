# A chaotic gait inside the 3:1 resonance of a sinusoidal floor (amplitude 4 cm, wavelength
# 4.25 m): the walker stays locked on average (mean stride = wavelength/3, the floor phase does
# not slide) but the phase within the lock never repeats. Largest Lyapunov exponent over 1000
# strides +0.104/s at d0 1e-6 and at 1e-4 (dt 1e-4), +0.092/s at dt 5e-5 from a state 150 s
# later; a touchdown multiplier of 29. Next to it, at 4.2 m, the lock is period-6
# (sinusoid_period6.yaml): a period-doubling route to chaos inside the resonance.
name: sinusoid_chaotic
duration: 100.0
dt: 1.0e-4
terrain: {type: sinusoid, amplitude: 0.04, wavelength: 4.25, start: 3.0}
walkers:
  - name: a
integration: {locate_events: true}
analysis: {start: 40.0, dynamics: true}
output: {log_rate: 50}
