# Rough floor: seeded random bumps up to 1 cm high, 0.5 m wide.
name: bumps
duration: 30.0
seed: 1
terrain: {type: bumps, height: 0.01, width: 0.5, start: 3.0}
walkers:
  - name: a
