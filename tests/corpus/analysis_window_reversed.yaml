# expect: error analysis.end
name: t
duration: 1
walkers: [{name: a}]
analysis: {start: 0.8, end: 0.5}
