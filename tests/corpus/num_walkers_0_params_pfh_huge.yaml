# expect: either walkers[0].params.pfh
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pfh": 1e+308}}], "output": {"rerun": false, "figures": false}}