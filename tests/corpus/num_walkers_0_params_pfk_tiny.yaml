# expect: either walkers[0].params.pfk
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pfk": 5e-324}}], "output": {"rerun": false, "figures": false}}