# expect: error name
name: t
name: u
duration: 1
walkers: [{name: a}]
