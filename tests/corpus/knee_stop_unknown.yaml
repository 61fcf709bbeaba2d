# expect: error walkers[0].params.knee_stop
name: t
duration: 1
walkers: [{name: a, params: {knee_stop: z}}]
