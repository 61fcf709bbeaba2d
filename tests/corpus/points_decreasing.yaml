# expect: error terrain
name: t
duration: 1
walkers: [{name: a}]
terrain: {type: profile, points: [[0, 0], [2, 0], [1, 0]]}
