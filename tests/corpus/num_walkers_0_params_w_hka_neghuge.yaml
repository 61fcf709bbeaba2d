# expect: either walkers[0].params.w_hka
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"w_hka": -1e+308}}], "output": {"rerun": false, "figures": false}}