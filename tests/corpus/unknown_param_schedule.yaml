# expect: error schedule[0].set.u9
name: t
duration: 1
walkers: [{name: a}]
schedule: [{walker: a, time: 0.1, set: {u9: 1}}]
