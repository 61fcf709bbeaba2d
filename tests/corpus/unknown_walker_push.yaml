# expect: error perturbations[0].walker
name: t
duration: 1
walkers: [{name: a}]
perturbations: [{walker: b, body: trunk, force: [1, 0], start: 0.1, duration: 0.1}]
