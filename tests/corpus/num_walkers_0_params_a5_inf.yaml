# expect: error walkers[0].params.a5
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"a5": .inf}}], "output": {"rerun": false, "figures": false}}