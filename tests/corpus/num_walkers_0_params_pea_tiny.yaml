# expect: either walkers[0].params.pea
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pea": 5e-324}}], "output": {"rerun": false, "figures": false}}