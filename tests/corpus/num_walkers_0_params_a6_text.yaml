# expect: error walkers[0].params.a6
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"a6": "5"}}], "output": {"rerun": false, "figures": false}}