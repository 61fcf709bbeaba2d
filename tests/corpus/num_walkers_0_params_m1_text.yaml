# expect: error walkers[0].params.m1
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"m1": "5"}}], "output": {"rerun": false, "figures": false}}