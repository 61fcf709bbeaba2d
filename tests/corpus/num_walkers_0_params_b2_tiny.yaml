# expect: either walkers[0].params.b2
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"b2": 5e-324}}], "output": {"rerun": false, "figures": false}}