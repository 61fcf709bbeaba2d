# expect: either walkers[0].params.g
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"g": 1e+308}}], "output": {"rerun": false, "figures": false}}