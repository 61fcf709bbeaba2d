# expect: either walkers[0].u0
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "u0": 5e-324}], "output": {"rerun": false, "figures": false}}