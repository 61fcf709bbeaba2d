# expect: either walkers[0].params.a7
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"a7": 1e+308}}], "output": {"rerun": false, "figures": false}}