# expect: error duration
{"name": "t", "duration": .inf, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}}