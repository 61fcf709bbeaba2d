# The gait's basin in push space (trunk): survival and recovery time over push force (forward
# positive, backward negative; 0.2 s) x onset phase of the stride. map.png: colour = recovery
# time, x = fell.
name: push_map_trunk
kind: sweep
base:
  name: push
  duration: 25.0
  walkers: [{name: a}]
  perturbations:
    - {walker: a, body: trunk, force: [0.0, 0.0], start: 10.0, duration: 0.2}
  integration: {locate_events: true}
vary:
  - path: perturbations.0.start
    label: onset_phase
    stride_phase: {walker: 0, after: 10.0}
    values: [0.0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875]
  - path: perturbations.0.force.0
    label: force_x
    from: -400.0
    to: 400.0
    step: 50.0
