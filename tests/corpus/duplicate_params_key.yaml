# expect: error walkers[0].params.l1
name: t
duration: 1
walkers: [{name: a, params: {l1: 0.5, l1: 0.6}}]
