# expect: error terrain.points
name: t
duration: 1
walkers: [{name: a}]
terrain: {type: profile, points: [[0, 0], [1]]}
