# expect: error walkers[0].params.a3
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"a3": "5"}}], "output": {"rerun": false, "figures": false}}