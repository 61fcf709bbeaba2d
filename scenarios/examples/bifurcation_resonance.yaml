# Fig. 12 at the 3:1 resonance of a 4 cm sinusoidal floor: stride length against the
# wavelength, continued down from 4.45 m (sliding, quasi-periodic) through the lock to 4.05 m
# in 1 cm steps (60 s holds, dt = 1e-4, located events; each new wavelength keeps the floor's
# phase under the walker). Expect three dots (period-3) at the tongue's edge, then nine, a
# chaotic smear, six, and bands again below the lock (sinusoid_resonance_map.yaml classifies
# single points with the three signals).
name: bifurcation_resonance
kind: sweep
mode: continuation
base:
  name: resonance
  duration: 10.0
  dt: 1.0e-4
  terrain: {type: sinusoid, amplitude: 0.04, wavelength: 4.45, start: 3.0}
  walkers: [{name: a}]
  integration: {locate_events: true}
vary:
  - {path: terrain.wavelength, from: 4.45, to: 4.05, step: -0.01}
continuation: {hold: 60.0, settle: 30.0}
