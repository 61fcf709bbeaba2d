# expect: error duration
name: t
duration: 1e9
walkers: [{name: a}]
