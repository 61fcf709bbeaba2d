# expect: either walkers[0].params.a4
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"a4": -1e+308}}], "output": {"rerun": false, "figures": false}}