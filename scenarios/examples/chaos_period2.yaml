# Paper §6-5 / Fig. 12: a period-2 gait. From the standard walk the knee and ankle
# oscillators' time constant tau is raised from 0.025 to 0.062 s over 20 s: the gait settles
# on a period-2 cycle (stride lengths alternate 1.109 / 1.261 m), sustained to the end.
# analysis.dynamics classifies it at dt = 2.5e-5 with recurrence, the 2-stride map's Floquet
# multipliers (all inside the unit circle) and the Lyapunov exponent (negative).
# (At tau = 0.060 the converged gait is still period-1, with a multiplier at -0.75: it is
# close to the flip. Integrated at dt = 1e-4 it already looks period-2 — a discretization
# effect the analysis step avoids.)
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
