# expect: error walkers[0].params.b2
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"b2": true}}], "output": {"rerun": false, "figures": false}}