# expect: either walkers[0].u0
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "u0": 1e+308}], "output": {"rerun": false, "figures": false}}