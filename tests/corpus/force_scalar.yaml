# expect: error perturbations[0].force
name: t
duration: 1
walkers: [{name: a}]
perturbations: [{walker: a, body: trunk, force: 5, start: 0.1, duration: 0.1}]
