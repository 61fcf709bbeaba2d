# expect: either walkers[0].params.m1
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"m1": 5e-324}}], "output": {"rerun": false, "figures": false}}