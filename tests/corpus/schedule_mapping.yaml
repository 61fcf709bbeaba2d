# expect: error schedule
name: t
duration: 1
walkers: [{name: a}]
schedule: {walker: a}
