# expect: error (top level)
name: t
duration: 1
walkers: [{name: a}, {name: a}]
