# expect: error duration
name: t
duration: 2001-12-14
walkers: [{name: a}]
