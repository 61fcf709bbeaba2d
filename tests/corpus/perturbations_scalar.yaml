# expect: error perturbations
name: t
duration: 1
walkers: [{name: a}]
perturbations: 3
