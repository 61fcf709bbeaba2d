# expect: either walkers[0].params.pfa
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pfa": 1e+308}}], "output": {"rerun": false, "figures": false}}