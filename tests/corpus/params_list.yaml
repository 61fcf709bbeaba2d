# expect: error walkers[0].params
name: t
duration: 1
walkers: [{name: a, params: [1, 2]}]
