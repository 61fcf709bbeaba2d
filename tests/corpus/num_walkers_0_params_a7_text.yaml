# expect: error walkers[0].params.a7
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"a7": "5"}}], "output": {"rerun": false, "figures": false}}