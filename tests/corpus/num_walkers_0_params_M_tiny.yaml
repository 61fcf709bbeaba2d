# expect: either walkers[0].params.M
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"M": 5e-324}}], "output": {"rerun": false, "figures": false}}