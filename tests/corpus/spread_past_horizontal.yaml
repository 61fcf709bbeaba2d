# expect: error walkers[0].start.spread
name: t
duration: 1
walkers: [{name: a, start: {spread: 1.6}}]
