# Paper §6-5 / Fig. 12: a period-2 gait. From the standard walk the knee and ankle
# oscillators' time constant tau is raised from 0.025 to 0.062 s over 20 s: the gait settles,
# slowly (near the flip the alternation grows by a few mm per stride for ~60 s), on a period-2
# cycle: stride lengths alternate 1.109 / 1.261 m, sustained to the end. analysis.dynamics
# classifies it with recurrence (period 2 over 100 strides), the 2-stride map's Floquet
# multipliers (leading 0.65, real) and the Lyapunov exponent (-0.19/s = ln 0.65 per 2 strides).
name: chaos_period2
duration: 100.0
dt: 1.0e-4
walkers:
  - name: a
schedule:
  - {walker: a, time: 10.0, set: {tau_knee_ankle: 0.062}, ramp: 20.0}
integration: {locate_events: true}
analysis: {start: 40.0, dynamics: true}
output: {log_rate: 50}
