# expect: either walkers[0].params.kk
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"kk": 5e-324}}], "output": {"rerun": false, "figures": false}}