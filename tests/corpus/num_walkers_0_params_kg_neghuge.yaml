# expect: either walkers[0].params.kg
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"kg": -1e+308}}], "output": {"rerun": false, "figures": false}}