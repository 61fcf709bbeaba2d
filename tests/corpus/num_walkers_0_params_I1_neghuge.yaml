# expect: either walkers[0].params.I1
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"I1": -1e+308}}], "output": {"rerun": false, "figures": false}}