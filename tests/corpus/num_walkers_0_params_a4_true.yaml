# expect: error walkers[0].params.a4
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"a4": true}}], "output": {"rerun": false, "figures": false}}