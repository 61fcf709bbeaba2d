# Paper §6-5: an aperiodic gait at low tonic input. From the standard walk u0 is lowered from
# 5.5 to 3.8 over 20 s: the stride length alternates long/short with an amplitude that drifts
# slowly (1.155 to 1.205 m) and never repeats over 100 strides; the return map is a thin
# line of slope -1. The multipliers at a touchdown are real, near -1 (-1.09, -1.00) and the
# exponent weakly positive (+0.08/s): classified "chaotic" — a candidate, not confirmed (the
# walker's Lyapunov estimate is biased, see README).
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
