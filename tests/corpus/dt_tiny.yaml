# expect: error dt
name: t
duration: 1000
dt: 1e-12
walkers: [{name: a}]
