# expect: error walkers[0].u0
name: t
duration: 1
walkers:
  - name: a
    u0: 5
    u0: 6
