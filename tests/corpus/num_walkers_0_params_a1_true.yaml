# expect: error walkers[0].params.a1
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"a1": true}}], "output": {"rerun": false, "figures": false}}