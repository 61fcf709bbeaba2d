# expect: reject
base: &b {name: a}
name: t
duration: 1
walkers: [{<<: *b}]
