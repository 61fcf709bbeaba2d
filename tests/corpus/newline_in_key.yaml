# expect: error x\ny
name: t
duration: 1
walkers: [{name: a}]
"x\ny": 1
