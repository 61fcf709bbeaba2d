# expect: error walkers[0].params.a8
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"a8": "5"}}], "output": {"rerun": false, "figures": false}}