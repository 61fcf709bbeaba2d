# expect: error terrain.seed
name: t
duration: 1
walkers: [{name: a}]
terrain: {type: bumps, height: 0.01, width: 0.5, seed: -3}
