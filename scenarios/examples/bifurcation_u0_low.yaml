# Fig. 12 on flat ground: stride length against u0, continued down from the walk at 5.5 to
# 3.5 (40 s holds, dt = 1e-4, located events; every stride of each hold's second half in
# bifurcation_diagram.png, the recurrence period in rows.csv). The route at low drive:
# period-1, a period-doubling (flip) near 3.87, then a torus (Neimark-Sacker of the
# period-2 cycle) below ~3.83 — see chaos_low_u0.yaml for the three-signal classification.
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
