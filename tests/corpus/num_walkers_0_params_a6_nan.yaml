# expect: error walkers[0].params.a6
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"a6": .nan}}], "output": {"rerun": false, "figures": false}}