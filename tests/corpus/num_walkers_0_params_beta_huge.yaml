# expect: either walkers[0].params.beta
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"beta": 1e+308}}], "output": {"rerun": false, "figures": false}}