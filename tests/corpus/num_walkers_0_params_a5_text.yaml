# expect: error walkers[0].params.a5
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"a5": "5"}}], "output": {"rerun": false, "figures": false}}