# expect: error walkers[0].params.m2
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"m2": "5"}}], "output": {"rerun": false, "figures": false}}