# Fig. 12 on a sinusoidal floor of wavelength 4 m (2.7 strides): stride length against the
# amplitude, continued up from a flat floor (amplitude 0) in 2.5 mm steps until the walker
# falls (40 s holds, dt = 1e-4, located events). A band = the stride follows the floor phase
# (quasi-periodic); k dots = locked to the floor.
name: bifurcation_sinusoid_amplitude
kind: sweep
mode: continuation
base:
  name: amp
  duration: 10.0
  dt: 1.0e-4
  terrain: {type: sinusoid, amplitude: 0.0, wavelength: 4.0, start: 3.0}
  walkers: [{name: a}]
  integration: {locate_events: true}
vary:
  - {path: terrain.amplitude, from: 0.0, to: 0.06, step: 0.0025}
continuation: {hold: 40.0, settle: 10.0}
