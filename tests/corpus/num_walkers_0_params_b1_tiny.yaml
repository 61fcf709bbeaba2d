# expect: either walkers[0].params.b1
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"b1": 5e-324}}], "output": {"rerun": false, "figures": false}}