# expect: error schedule[0].ramp
name: t
duration: 1
walkers: [{name: a}]
schedule: [{walker: a, time: 0.1, set: {u0: 6}, ramp: 1e12}]
