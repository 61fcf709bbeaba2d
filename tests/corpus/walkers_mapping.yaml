# expect: error walkers
name: t
duration: 1
walkers: {name: a}
