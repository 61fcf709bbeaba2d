# Paper §6-5 / Fig. 12 on flat ground: a quasi-periodic gait (a torus) at low tonic input.
# From the standard walk u0 is lowered from 5.5 to 3.8 over 20 s. Going down in u0
# (bifurcation_u0_low.yaml) the walk stays period-1 to ~3.9, where its stride map has a complex
# pair at -0.94 +- 0.07i (|0.945|: a perturbation returns as a slowly decaying long/short
# alternation); at 3.85 the pair is on the unit circle (|1.000|), and below it the gait is
# quasi-periodic: a long/short alternation whose amplitude is modulated slowly, never repeating
# over 400 strides (stride 1.154-1.205 m at 3.8), exponent +0.0005/s over 1000 strides (~0).
# A Neimark-Sacker bifurcation of the period-1 cycle, with a rotation near one half. Sustained
# for the 100 s here.
name: chaos_low_u0
duration: 100.0
dt: 1.0e-4
walkers:
  - name: a
schedule:
  - {walker: a, time: 10.0, set: {u0: 3.8}, ramp: 20.0}
integration: {locate_events: true}
analysis: {start: 40.0, dynamics: true}
output: {log_rate: 50}
