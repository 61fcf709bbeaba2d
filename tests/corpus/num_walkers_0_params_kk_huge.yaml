# expect: either walkers[0].params.kk
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"kk": 1e+308}}], "output": {"rerun": false, "figures": false}}