# expect: error duration
name: t
duration: 4000
walkers: [{name: a}, {name: b}, {name: c}]
output: {log_rate: 4000}
