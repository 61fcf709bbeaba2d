# Fig. 12 on a sinusoidal floor of amplitude 1 cm: stride length against the wavelength,
# continued down from 6 m (4 strides) to 1 m in 0.1 m steps (40 s holds, dt = 1e-4, located
# events). Each new wavelength keeps the floor's phase under the walker (the waves ahead
# stretch). Locking to the floor shows as k dots (period k), quasi-periodic gaits as bands.
name: bifurcation_sinusoid_wavelength
kind: sweep
mode: continuation
base:
  name: wave
  duration: 10.0
  dt: 1.0e-4
  terrain: {type: sinusoid, amplitude: 0.01, wavelength: 6.0, start: 3.0}
  walkers: [{name: a}]
  integration: {locate_events: true}
vary:
  - {path: terrain.wavelength, from: 6.0, to: 1.0, step: -0.1}
continuation: {hold: 40.0, settle: 10.0}
