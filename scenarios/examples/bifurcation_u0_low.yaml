# Fig. 12 on flat ground: stride length against u0, continued down from the walk at 5.5 to
# 3.5 (40 s holds, dt = 1e-4, located events; every stride of each hold's second half in
# bifurcation_diagram.png, the recurrence period in rows.csv). The route at low drive:
# period-1, then a torus below ~3.85 (a Neimark-Sacker bifurcation; the stride map's complex
# pair near -1 crosses the unit circle): see chaos_low_u0.yaml. Near it the 40 s holds still
# show the slowly decaying long/short alternation as two clusters.
name: bifurcation_u0_low
kind: sweep
mode: continuation
base:
  name: u0_low
  duration: 10.0
  dt: 1.0e-4
  walkers: [{name: a}]
  integration: {locate_events: true}
vary:
  - {path: walkers.0.u0, from: 5.5, to: 3.5, step: -0.05}
continuation: {hold: 40.0, settle: 10.0}
