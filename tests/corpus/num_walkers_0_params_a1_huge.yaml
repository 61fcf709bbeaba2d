# expect: either walkers[0].params.a1
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"a1": 1e+308}}], "output": {"rerun": false, "figures": false}}