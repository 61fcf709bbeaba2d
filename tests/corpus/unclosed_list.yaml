# expect: reject
name: t
walkers: [ {name: a}
