# expect: error duration
name: t
duration: 1:30
walkers: [{name: a}]
