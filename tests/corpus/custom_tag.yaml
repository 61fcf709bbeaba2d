# expect: reject
name: !shout t
duration: 1
walkers: [{name: a}]
