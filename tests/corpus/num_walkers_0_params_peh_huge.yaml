# expect: either walkers[0].params.peh
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"peh": 1e+308}}], "output": {"rerun": false, "figures": false}}