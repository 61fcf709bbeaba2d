# expect: either walkers[0].start.spread
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "start": {"spread": 5e-324}}], "output": {"rerun": false, "figures": false}}