# expect: error schedule[1].set.m1
name: t
duration: 1
walkers: [{name: a}]
schedule: [{walker: a, time: 0.1, set: {u0: 6}}, {walker: a, time: 0.2, set: {m1: -1}}]
