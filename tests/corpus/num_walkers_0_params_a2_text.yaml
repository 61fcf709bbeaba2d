# expect: error walkers[0].params.a2
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"a2": "5"}}], "output": {"rerun": false, "figures": false}}