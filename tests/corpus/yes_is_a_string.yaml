# expect: error output.rerun
name: t
duration: 1
walkers: [{name: a}]
output: {rerun: yes}
