# expect: either walkers[0].params.pea
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pea": 1e+308}}], "output": {"rerun": false, "figures": false}}