# §6-4: a higher tonic input. The paper shows running at u0 = 8.3; here u0 is raised from the
# walk at 5.5 to 8.3 over 10 s (see the u0 study for what this model does there).
name: running
duration: 30.0
walkers:
  - name: a
schedule:
  - {walker: a, time: 5.0, set: {u0: 8.3}, ramp: 10.0}
analysis: {start: 20.0}
