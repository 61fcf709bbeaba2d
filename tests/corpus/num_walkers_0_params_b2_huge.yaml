# expect: either walkers[0].params.b2
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"b2": 1e+308}}], "output": {"rerun": false, "figures": false}}