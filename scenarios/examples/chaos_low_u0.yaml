# Paper §6-5 / Fig. 12 on flat ground: a quasi-periodic gait (a torus) at low tonic input.
# From the standard walk u0 is lowered from 5.5 to 3.8 over 20 s. Going down in u0
# (bifurcation_u0_low.yaml) the walk is period-1 to ~3.9 (a multiplier pair at |0.95| near -1),
# period-2 at 3.85 (the 2-stride map's complex pair at |0.99|: about to cross the unit circle),
# and from 3.82 to 3.7 quasi-periodic: the long/short alternation's amplitude is modulated
# slowly and never repeats over 400 strides (stride 1.154-1.205 m), exponent +0.0005/s over
# 1000 strides (~0).
# A Neimark-Sacker bifurcation of the period-2 cycle. Sustained for the 100 s here.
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
