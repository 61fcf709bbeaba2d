# expect: ok
name: t
duration: 3e-1
walkers: [{name: a}]
output: {rerun: false, figures: false}
