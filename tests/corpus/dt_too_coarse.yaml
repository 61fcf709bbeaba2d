# expect: error dt
name: t
duration: 1
dt: 0.01
walkers: [{name: a}]
