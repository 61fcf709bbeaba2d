# expect: error coupling.edges[0]
name: t
duration: 1
walkers: [{name: a}, {name: b}]
coupling: {edges: [{listener: a, source: a}]}
