# expect: error duration
name: t
duration: null
walkers: [{name: a}]
