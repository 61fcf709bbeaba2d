# expect: error walkers[0]
name: t
duration: 1
walkers: [a]
