# expect: ok
name: t
duration: 0x1
walkers: [{name: a}]
output: {rerun: false, figures: false}
