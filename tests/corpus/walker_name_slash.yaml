# expect: error walkers[0].name
name: t
duration: 1
walkers: [{name: ../x}]
