# expect: either walkers[0].params.l2
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"l2": 5e-324}}], "output": {"rerun": false, "figures": false}}