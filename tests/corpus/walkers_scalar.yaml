# expect: error walkers
name: t
duration: 1
walkers: 5
