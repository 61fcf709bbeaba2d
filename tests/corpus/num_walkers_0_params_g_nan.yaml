# expect: error walkers[0].params.g
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"g": .nan}}], "output": {"rerun": false, "figures": false}}