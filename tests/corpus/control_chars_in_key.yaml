# expect: error na\x07me
name: t
duration: 1
walkers: [{name: a}]
"na\ame": 1
