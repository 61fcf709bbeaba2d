# expect: error name
name: ../../etc
duration: 1
walkers: [{name: a}]
