# expect: either walkers[0].params.M
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"M": 1e+308}}], "output": {"rerun": false, "figures": false}}