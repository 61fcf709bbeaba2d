# expect: either walkers[0].start.spread
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "start": {"spread": 1e+308}}], "output": {"rerun": false, "figures": false}}