# expect: either walkers[0].params.g
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"g": 5e-324}}], "output": {"rerun": false, "figures": false}}