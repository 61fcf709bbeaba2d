# The 3:1 resonance of a 4 cm sinusoidal floor (three strides per wave): wavelength 4.10-4.40 m
# in 2.5 cm steps, each run 100 s and then classified by the three signals (gait_class, period,
# lyapunov_per_s, leading_multiplier in rows.csv). Measured: period-6 at 4.15-4.2, chaotic at
# 4.225-4.25 (exponent +0.065/+0.096 /s), period-9 at 4.275, period-3 at 4.3-4.325 (near the
# tongue's edge), quasi-periodic (sliding, +0.02/s) above; at 4.1-4.125 aperiodic with +0.03 to
# +0.05/s, at the edge of the "zero" band. About 4 minutes on two cores.
name: sinusoid_resonance_map
kind: sweep
base:
  name: resonance
  duration: 100.0
  dt: 1.0e-4
  terrain: {type: sinusoid, amplitude: 0.04, wavelength: 4.25, start: 3.0}
  walkers: [{name: a}]
  integration: {locate_events: true}
  analysis: {start: 40.0, dynamics: true}
  output: {rerun: false, figures: false}
vary:
  - {path: terrain.wavelength, from: 4.1, to: 4.4, step: 0.025}
