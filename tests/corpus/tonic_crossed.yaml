# expect: error coupling.tonic
name: t
duration: 1
walkers: [{name: a}, {name: b}]
coupling: {tonic: {u0_min: 8, u0_max: 6}}
