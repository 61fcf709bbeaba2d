# expect: error coupling
name: t
duration: 1
walkers: [{name: a}, {name: b}]
coupling: {topology: leader_follower}
