# One-way coupling (b follows a; a hears nothing), b's legs 4% longer and b starting 0.4 m
# behind: the phase at which b locks is set by the pulse latency — the delay after a's
# touchdown at which b's hip oscillator is kicked. Measured (25-40 s, sync_profile.png):
# latency 0 -> -55 deg, 0.1 -> -33, 0.15 -> -16, 0.2 (the default) -> +7 (in step),
# 0.25 -> +30, then a jump: 0.35-0.7 -> +112..+160; not locked at 0.3 and 0.8. |dx| <= 0.11 m
# throughout (the tonic rule). A latency map for a follower that should walk at a chosen phase.
name: one_way_latency_map
kind: sweep
base:
  name: one_way
  duration: 40.0
  walkers:
    - name: a
    - name: b
      params: {l1: 0.52, l2: 0.624}
      start: {x: -0.4}
  coupling:
    start: 3.0
    pulse: {amplitude: 1.5, latency: 0.2, duration: 0.05}
    tonic: {kx: 6.0}
    topology: leader_follower
    leader: a
  analysis: {start: 25.0}
  output: {rerun: false, figures: false}
vary:
  - {path: coupling.pulse.latency, values: [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.6, 0.7, 0.8]}
