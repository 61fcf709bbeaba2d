# expect: either walkers[0].params.pfh
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pfh": 5e-324}}], "output": {"rerun": false, "figures": false}}