# expect: error terrain
name: t
duration: 1
walkers: [{name: a}]
terrain: flat
