# expect: error duration
name: t
duration: true
walkers: [{name: a}]
