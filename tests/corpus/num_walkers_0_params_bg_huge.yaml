# expect: either walkers[0].params.bg
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"bg": 1e+308}}], "output": {"rerun": false, "figures": false}}