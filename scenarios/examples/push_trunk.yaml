# Fig. 6: 288 N forward on the trunk for 0.2 s; longer 2nd step, shorter 3rd, back in ~4 cycles.
name: push_trunk
duration: 20.0
walkers:
  - name: a
perturbations:
  - {walker: a, body: trunk, force: [288.0, 0.0], start: 10.0, duration: 0.2}
integration: {locate_events: true}
analysis: {start: 15.0}
