# expect: either walkers[0].params.pek
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pek": 1e+308}}], "output": {"rerun": false, "figures": false}}