# expect: error terrain
name: t
duration: 1
walkers: [{name: a}]
terrain: {type: bumps, height: 0.01, width: 1e-9, length: 400}
