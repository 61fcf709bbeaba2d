# expect: either walkers[0].params.pfa
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pfa": 5e-324}}], "output": {"rerun": false, "figures": false}}