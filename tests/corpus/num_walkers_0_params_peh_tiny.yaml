# expect: either walkers[0].params.peh
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"peh": 5e-324}}], "output": {"rerun": false, "figures": false}}