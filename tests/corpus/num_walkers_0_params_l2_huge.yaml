# expect: either walkers[0].params.l2
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"l2": 1e+308}}], "output": {"rerun": false, "figures": false}}