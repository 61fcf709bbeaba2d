# expect: error seed
{"name": "t", "duration": 0.3, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}, "seed": .inf}