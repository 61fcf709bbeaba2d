# expect: either walkers[0].start.x
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "start": {"x": 1e+308}}], "output": {"rerun": false, "figures": false}}